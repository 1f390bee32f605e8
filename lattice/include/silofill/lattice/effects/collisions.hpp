// Mover-mover collisions with restitution (physics.md §1.4.5): a colliding configuration scatters
// elastically with probability epsilon, otherwise its colliding movers stop and join the node's rest
// particles (when the rest capacity allows; else the collision is elastic). Momentum is conserved either way.
// Species ride with their particles: a rotated configuration rotates its species bits; stopping movers keep
// their species as rest particles.
#pragma once

#include <bit>

#include "silofill/lattice/collision_table.hpp"
#include "silofill/lattice/node.hpp"
#include "silofill/lattice/random.hpp"
#include "silofill/lattice/rules.hpp"

namespace silofill::lattice::effects {

// Species bits for a new mask of the same size: rotated along when the new mask is a rotation of the old,
// otherwise the up movers take the new channels in order.
inline std::uint8_t carry_species(std::uint8_t from, std::uint8_t from_up, std::uint8_t to) {
  if (from_up == 0) return 0;
  for (int r = 1; r < 6; ++r)
    if (rotate_mask(from, r) == to) return rotate_mask(from_up, r);
  int ups = std::popcount(static_cast<unsigned>(from_up));
  std::uint8_t out = 0;
  for (int k = 0; k < 6 && ups > 0; ++k)
    if (to & (1u << k)) {
      out = static_cast<std::uint8_t>(out | (1u << k));
      --ups;
    }
  return out;
}

inline void apply_collisions(Node& n, RandomStream& rng, const Rules& rules, Counters& counters) {
  const std::uint8_t mask = n.movers;
  const CollisionOutcomes& o = rules.collisions[mask];
  if (o.elastic_count == 0) return;
  bool elastic = rng.bernoulli(rules.epsilon);
  std::uint8_t keep = 0;
  if (!elastic) {
    keep = o.keep[rng.below(o.dissipative_count)];
    const int stopping = std::popcount(static_cast<unsigned>(mask & ~keep));
    if (n.rest + stopping > rules.params.rest_capacity) elastic = true;
  }
  if (elastic) {
    const std::uint8_t to = o.elastic[rng.below(o.elastic_count)];
    n.movers_up = carry_species(mask, n.movers_up, to);
    n.movers = to;
    ++counters.elastic;
    return;
  }
  const auto stopped = static_cast<std::uint8_t>(mask & ~keep);
  n.rest = static_cast<std::uint8_t>(n.rest + std::popcount(static_cast<unsigned>(stopped)));
  n.rest_up =
      static_cast<std::uint8_t>(n.rest_up + std::popcount(static_cast<unsigned>(stopped & n.movers_up)));
  n.movers = keep;
  n.movers_up = static_cast<std::uint8_t>(n.movers_up & keep);
  ++counters.dissipative;
}

// A mover passing a node whose rest particles are not wall-connected. `pass`: nothing happens. `exchange`:
// the mover comes to rest and a rest particle moves on with its momentum (only the species change hands).
inline void apply_rest_rule(Node& n, RandomStream& rng, const Rules& rules) {
  if (rules.params.rest_rule != RestRule::exchange || n.rest == 0 || n.is(kConnected)) return;
  for (int k = 0; k < 6; ++k) {
    if (!(n.movers & (1u << k))) continue;
    const bool mover_up = n.movers_up & (1u << k);
    const bool rest_up = rng.below(n.rest) < n.rest_up;
    if (mover_up == rest_up) continue;
    n.movers_up = static_cast<std::uint8_t>(n.movers_up ^ (1u << k));
    n.rest_up = static_cast<std::uint8_t>(rest_up ? n.rest_up - 1 : n.rest_up + 1);
  }
}

}  // namespace silofill::lattice::effects
