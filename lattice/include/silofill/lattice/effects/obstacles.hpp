// Movers about to enter an obstacle (physics.md §1.4.5): a bulk or wall-connected node, a wall node, or a
// free rest node that this step's arrivals would overfill. With probability mu (mu_wall at the vessel) the
// mover stops — on its own node, or on the bulk node it hit (StopSite) — otherwise it is reflected
// (Reflection) and the pile takes the momentum. A reflected mover whose new channel is taken or whose new
// target is an obstacle too tries bounce-back, then the channels next to its reflected direction; if
// nothing is free it stops where it is (a node never holds more than six particles, and stopping changes no
// count).
//
// Species (Mixture = true): the mover of species a stops with mu_ab, b the species of the obstacle's
// particle it meets, drawn with the obstacle's composition — in one draw, with the averaged threshold
// Rules::friction (the same draw as for one species). The wall friction mu_wall is the same for both species.
// A mover that stops on an inactive bulk node is recorded in `deposits` (two species only; null otherwise).
//
// Erosion (Erosion = true, erosion.hpp): a mover that does not stop at an erodible node loosens it (queued in
// `loosened`) and then enters it keeping its direction (ErosionMover::pass) or is reflected (reflect). A
// mover that drew a stop but had no room to rest is reflected and loosens nothing; the vessel is never
// loosened. With LooseNode::obstacle a loosened node is an obstacle (kHeld) that cannot be loosened again.
//
// Runners (Erosion only, ErosionRelease::run): a runner that meets an obstacle other than the vessel stops on
// its own node whatever mu is, when there is room (else it is handled as any mover); after any contact it is
// a runner no more. A runner that meets nothing keeps its channel and stays a runner.
#pragma once

#include <bit>
#include <vector>

#include "silofill/lattice/deposits.hpp"
#include "silofill/lattice/effects/erosion.hpp"
#include "silofill/lattice/grid.hpp"
#include "silofill/lattice/random.hpp"
#include "silofill/lattice/rules.hpp"

namespace silofill::lattice::effects {

template <bool Friction, bool Mixture, bool Erosion = false>
void resolve_obstacles(Grid& grid, NodeIndex at, RandomStream& rng, const Rules& rules, Counters& counters,
                       Deposits* deposits, std::vector<NodeIndex>* loosened = nullptr) {
  Node& n = grid[at];
  std::uint8_t pending = n.movers;
  if (pending == 0) return;
  const std::uint8_t up_bits = Mixture ? n.movers_up : 0;
  std::uint8_t result = 0, result_up = 0, result_runners = 0;
  auto place = [&](int channel, bool up) {
    result = static_cast<std::uint8_t>(result | (1u << channel));
    if constexpr (Mixture)
      if (up) result_up = static_cast<std::uint8_t>(result_up | (1u << channel));
  };
  auto blocked = [&](NodeIndex t) { return grid.inside(t) && grid[t].obstacle(); };
  auto rest_here = [&](bool up) {
    ++n.rest;
    if constexpr (Mixture)
      if (up) ++n.rest_up;
  };
  // A friction stop on a loosened node ends its loosening under LooseUntil::stop.
  const bool stop_ends_loose = Erosion && rules.params.loose_until == LooseUntil::stop;

  const auto& offsets = grid.offsets(at);  // held here: the node stores below would make neighbour() redo it
  auto neighbour = [&](int k) { return Grid::along(at, offsets, k); };
  // The pending channels in ascending order (pending only loses bits in the loop): a branch per mover, not
  // six on random bits.
  while (pending != 0) {
    const int k = std::countr_zero(static_cast<unsigned>(pending));
    const auto bit = static_cast<std::uint8_t>(1u << k);
    pending = static_cast<std::uint8_t>(pending & ~bit);
    const bool up = up_bits & bit;
    const NodeIndex target = neighbour(k);
    if (!blocked(target)) {  // free, or out through the open top
      place(k, up);
      if constexpr (Erosion)
        if (n.runners & bit) result_runners = static_cast<std::uint8_t>(result_runners | bit);
      continue;
    }
    Node& hit = grid[target];
    if constexpr (Erosion) {
      if ((n.runners & bit) && !hit.is(kWall) && n.rest < rules.params.rest_capacity) {
        rest_here(up);
        ++counters.runner_stops;
        continue;
      }
    }
    [[maybe_unused]] bool stopping = false;
    if constexpr (Friction) {
      const bool wall = hit.is(kWall);
      std::uint64_t mu = rules.mu;
      if constexpr (Mixture) mu = rules.friction(up ? kUp : kDn, hit.rest, hit.rest_up);
      stopping = rng.bernoulli(wall ? rules.mu_wall : mu);
      if (stopping) {
        if (rules.params.stop_site == StopSite::on_obstacle && !wall && hit.is(kBulk) &&
            hit.particles() < kNodeCapacity && hit.rest < rules.params.rest_capacity) {
          ++hit.rest;
          if constexpr (Mixture) {
            if (up) ++hit.rest_up;
            // An active bulk node's gains are recorded by the step (silo_step.cpp), others here.
            if (!hit.is(kActive)) deposits->add(grid.column(target), 1, up ? 1 : 0);
          }
          ++counters.friction_stops;
          continue;
        }
        if (n.rest < rules.params.rest_capacity) {
          rest_here(up);
          if (stop_ends_loose) n.flags = static_cast<std::uint8_t>(n.flags & ~(kLoose | kHeld));
          ++counters.friction_stops;
          continue;
        }
      }
    }
    if constexpr (Erosion) {
      if (!stopping && erodible(grid, target, hit, rules.params.erosion_reach)) {
        loosen(grid, target, hit, *loosened, deposits, counters,
               rules.params.loose_node == LooseNode::obstacle);
        if (rules.params.erosion_mover == ErosionMover::pass) {
          place(k, up);
          continue;
        }
      }
    }
    bool reflected = false;
    const int sense = rules.params.reflection == Reflection::slide ? rng.below(2) : 0;
    for (int candidate : rules.reflect_candidates[sense][k]) {
      const auto cbit = static_cast<std::uint8_t>(1u << candidate);
      if ((result | pending) & cbit) continue;
      const NodeIndex t = neighbour(candidate);
      if (!grid.inside(t) || grid[t].obstacle()) continue;
      place(candidate, up);
      reflected = true;
      break;
    }
    if (reflected) {
      ++counters.reflections;
    } else {
      rest_here(up);
      ++counters.forced_stops;
    }
  }
  n.movers = result;
  if constexpr (Erosion) n.runners = result_runners;
  if constexpr (Mixture) n.movers_up = result_up;
}

}  // namespace silofill::lattice::effects
