// Mover-mover collisions with restitution (physics.md §1.4.5): a colliding configuration scatters
// elastically with probability epsilon, otherwise its colliding movers stop and join the node's rest
// particles (when the rest capacity allows; else the collision is elastic). Momentum is conserved either way.
//
// Species (Mixture = true) ride with their particles. In an elastic collision the particles turn together by
// the smallest rotation that maps the old configuration onto the new one: +-60 deg for the FHP pairs (the
// sense the outcome says) and triples (either sense, drawn); an outcome that is no rotation
// (CollisionSet::all only) puts the up particles on a random subset of the new channels. Stopping movers keep
// their species as rest particles. These draws come from the species stream, never from the dynamics' stream.
#pragma once

#include <bit>

#include "silofill/lattice/collision_table.hpp"
#include "silofill/lattice/node.hpp"
#include "silofill/lattice/random.hpp"
#include "silofill/lattice/rules.hpp"

namespace silofill::lattice::effects {

// Species bits after the movers `from` (up ones `from_up`) scattered into `to` (same number of movers).
inline std::uint8_t carry_species(std::uint8_t from, std::uint8_t from_up, std::uint8_t to,
                                  RandomStream& species) {
  if (from_up == 0) return 0;
  if (from_up == from) return to;
  constexpr int kBySize[3][2] = {{1, 5}, {2, 4}, {3, 3}};  // rotations of 60, 120 and 180 degrees
  for (const auto& pair : kBySize) {
    const bool first = rotate_mask(from, pair[0]) == to, second = rotate_mask(from, pair[1]) == to;
    if (first && second && pair[0] != pair[1]) return rotate_mask(from_up, pair[species.below(2)]);
    if (first) return rotate_mask(from_up, pair[0]);
    if (second) return rotate_mask(from_up, pair[1]);
  }
  // No rotation: a uniformly random subset of the new channels, of the size of the up group.
  int need = std::popcount(static_cast<unsigned>(from_up)), left = std::popcount(static_cast<unsigned>(to));
  std::uint8_t out = 0;
  for (int k = 0; k < 6 && need > 0; ++k) {
    if (!(to & (1u << k))) continue;
    if (species.below(left) < need) {
      out = static_cast<std::uint8_t>(out | (1u << k));
      --need;
    }
    --left;
  }
  return out;
}

template <bool Mixture>
void apply_collisions(Node& n, RandomStream& rng, RandomStream* species, const Rules& rules,
                      Counters& counters) {
  const std::uint8_t mask = n.movers;
  const CollisionOutcomes& o = rules.collisions[mask];
  if (o.elastic_count == 0) return;
  n.runners = 0;  // a collision matures every runner of the node (ErosionRelease::run)
  bool elastic = rng.bernoulli(rules.epsilon);
  std::uint8_t keep = 0;
  if (!elastic) {
    keep = o.keep[rng.below(o.dissipative_count)];
    const int stopping = std::popcount(static_cast<unsigned>(mask & ~keep));
    if (n.rest + stopping > rules.params.rest_capacity) elastic = true;
  }
  if (elastic) {
    const std::uint8_t to = o.elastic[rng.below(o.elastic_count)];
    if constexpr (Mixture) n.movers_up = carry_species(mask, n.movers_up, to, *species);
    n.movers = to;
    ++counters.elastic;
    return;
  }
  const auto stopped = static_cast<std::uint8_t>(mask & ~keep);
  n.rest = static_cast<std::uint8_t>(n.rest + std::popcount(static_cast<unsigned>(stopped)));
  n.movers = keep;
  if constexpr (Mixture) {
    n.rest_up =
        static_cast<std::uint8_t>(n.rest_up + std::popcount(static_cast<unsigned>(stopped & n.movers_up)));
    n.movers_up = static_cast<std::uint8_t>(n.movers_up & keep);
  }
  ++counters.dissipative;
}

// A mover passing a node whose rest particles are not wall-connected. `pass`: nothing happens. `exchange`:
// the mover comes to rest and a rest particle, drawn with the node's composition, moves on with its momentum.
// The particles are identical but for their species, so only species change hands: for one species the rule
// does nothing at all and is compiled out.
template <bool Mixture>
void apply_rest_rule(Node& n, RandomStream* species, const Rules& rules) {
  if constexpr (Mixture) {
    if (rules.params.rest_rule != RestRule::exchange || n.rest == 0 || n.is(kConnected)) return;
    for (int k = 0; k < 6; ++k) {
      if (!(n.movers & (1u << k))) continue;
      const bool mover_up = n.movers_up & (1u << k);
      const bool rest_up = species->below(n.rest) < n.rest_up;
      if (mover_up == rest_up) continue;
      n.movers_up = static_cast<std::uint8_t>(n.movers_up ^ (1u << k));
      n.rest_up = static_cast<std::uint8_t>(rest_up ? n.rest_up - 1 : n.rest_up + 1);
    }
  } else {
    (void)n;
    (void)species;
    (void)rules;
  }
}

}  // namespace silofill::lattice::effects
