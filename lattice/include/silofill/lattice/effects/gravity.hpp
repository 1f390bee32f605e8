// Gravity (physics.md §1.4.4): each non-bulk particle feels it with probability g per step. A mover turns
// toward down by the rule's map (rotate or reflect); a rest particle of a non-bulk node starts falling SW or
// SE (at random; RestFall::free: only toward a lower neighbour that is not an obstacle). A particle whose new
// channel is taken (or, for free, whose lower neighbours are both obstacles) stays as it is.
//
// The grains of a loosened node with ErosionRelease::run leave as runners instead (lattice_params.hpp): with
// g_loose each, into an open channel — SW or SE (in random order), else W or E (in random order) — and a
// grain with no open channel stays. A turning runner stays a runner.
//
// Species (Mixture = true): a turning mover keeps its species; which rest particle starts falling is drawn
// with the node's composition from the species stream (`species`, unused and null for one species).
#pragma once

#include "silofill/lattice/node.hpp"
#include "silofill/lattice/random.hpp"
#include "silofill/lattice/rules.hpp"

namespace silofill::lattice::effects {

template <bool Mixture>
void move_channel(Node& n, int from, int to) {
  const auto f = static_cast<std::uint8_t>(1u << from), t = static_cast<std::uint8_t>(1u << to);
  n.movers = static_cast<std::uint8_t>((n.movers & ~f) | t);
  if constexpr (Mixture)
    if (n.movers_up & f) n.movers_up = static_cast<std::uint8_t>((n.movers_up & ~f) | t);
  if (n.runners & f) n.runners = static_cast<std::uint8_t>((n.runners & ~f) | t);
}

// The channel a starting rest particle takes (-1: none). `open`: the channels whose neighbour is not an
// obstacle (bits 4, 5 for RestFall::free; bits 0, 3, 4, 5 for runners).
inline int starting_channel(const Node& n, RandomStream& rng, const Rules& rules, std::uint8_t open,
                            bool runner) {
  const auto vacant = static_cast<std::uint8_t>(~n.movers);
  if (runner) {
    const int down = rng.below(2) ? 4 : 5, side = rng.below(2) ? 3 : 0;
    for (int c : {down, 9 - down, side, 3 - side})
      if (open & vacant & (1u << c)) return c;
    return -1;
  }
  const int first = rng.below(2) ? 4 : 5;  // SW or SE
  const auto allowed =
      static_cast<std::uint8_t>((rules.params.rest_fall == RestFall::free ? open : 0x30) & vacant);
  const int to = (allowed & (1u << first)) ? first : 9 - first;
  return (allowed & (1u << to)) ? to : -1;
}

// `open_below`: the lower channels (bit 4 SW, bit 5 SE) whose target is not an obstacle, read only by
// RestFall::free; for the runners of a loosened node, bits 0 (E) and 3 (W) as well.
template <bool Mixture>
void apply_gravity(Node& n, RandomStream& rng, RandomStream* species, const Rules& rules,
                   std::uint8_t open_below = 0x30) {
  // Channels nearest to down first, so that a turning mover never blocks one that turns after it needlessly.
  constexpr int kOrder[4] = {0, 3, 1, 2};  // E, W, NE, NW (SW and SE are down already)
  for (int k : kOrder) {
    if (!(n.movers & (1u << k))) continue;
    if (!rng.bernoulli(rules.g)) continue;
    const int to = rules.gravity_map[k];
    if (!(n.movers & (1u << to))) move_channel<Mixture>(n, k, to);
  }
  if (n.rest == 0 || n.is(kBulk)) return;
  const std::uint64_t restart = n.is(kLoose) ? rules.g_loose : rules.g_rest;
  const bool runner = rules.runners && n.is(kLoose);
  for (int particle = n.rest; particle > 0; --particle) {
    if (!rng.bernoulli(restart)) continue;
    const int to = starting_channel(n, rng, rules, open_below, runner);
    if (to < 0) continue;
    --n.rest;
    n.movers = static_cast<std::uint8_t>(n.movers | (1u << to));
    if (runner) n.runners = static_cast<std::uint8_t>(n.runners | (1u << to));
    if constexpr (Mixture) {
      const bool up = n.rest_up > 0 && (n.rest_up > n.rest || species->below(n.rest + 1) < n.rest_up);
      if (up) {
        --n.rest_up;
        n.movers_up = static_cast<std::uint8_t>(n.movers_up | (1u << to));
      }
    }
  }
}

}  // namespace silofill::lattice::effects
