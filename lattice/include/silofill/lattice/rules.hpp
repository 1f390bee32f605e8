// The rules of one run, resolved once from LatticeParams into what the hot loop reads: 32-bit Bernoulli
// thresholds, direction maps and the collision table. Variant names are looked up here, never per node.
#pragma once

#include <array>
#include <cstdint>

#include "silofill/lattice/collision_table.hpp"
#include "silofill/lattice/lattice_params.hpp"
#include "silofill/lattice/node.hpp"

namespace silofill::lattice {

struct Rules {
  explicit Rules(const LatticeParams& p);

  LatticeParams params;
  std::uint64_t g, g_rest, g_loose, epsilon, mu, mu_wall;  // thresholds
  bool runners = false;                                    // erosion on with ErosionRelease::run
  std::uint64_t run_mature = 0;                            // threshold
  std::array<std::uint8_t, 6> gravity_map{};      // direction a mover turns to under gravity (itself: none)
  std::array<std::uint8_t, 6> reflect_map{};      // direction after a non-stopping obstacle contact
  // Channels tried in turn for a mover reflected from direction k, [sense][k]: the reflection, bounce-back,
  // then the neighbours of the reflected direction (+-60 deg, +-120 deg). Reflection::slide: k turned by
  // 60 deg in the drawn sense (0: counter-clockwise first), then the other way, then by 120 deg each way,
  // then bounce-back; the other reflections do not draw and have the same list for both senses.
  std::array<std::array<std::array<std::uint8_t, 5>, 6>, 2> reflect_candidates{};
  CollisionTable collisions;

  // Two species. Feed: a draw u < feed enters a particle, of species up when u < feed_up.
  std::uint64_t feed = 0, feed_up = 0;
  // Friction of a mover of species a at an obstacle node holding `rest` particles, `up` of them up:
  // mu_ab averaged over the node's particles — the stopping probability when the particle b it meets is
  // drawn with the node's composition — as an integer average of the thresholds, so that equal frictions
  // give exactly the one-species threshold. A node without particles (none should be an obstacle) uses
  // mu_aa.
  std::array<std::array<std::array<std::uint64_t, kNodeCapacity + 1>, kNodeCapacity + 1>, 2> species_mu{};
  std::uint64_t friction(int mover, int rest, int up) const { return species_mu[mover][rest][up]; }
};

// Per-member event counters; all but `lost` are diagnostics.
struct Counters {
  std::int64_t injected = 0;
  std::int64_t injection_blocked = 0;  // feed attempts whose entry slot was full (not injected, counted)
  std::int64_t lost = 0;               // left through the open top
  // The up species' share of the three (two-species runs; dn = total - up).
  std::int64_t injected_up = 0, injection_blocked_up = 0, lost_up = 0;
  std::int64_t elastic = 0, dissipative = 0;
  std::int64_t friction_stops = 0, reflections = 0, forced_stops = 0;
  std::int64_t full_marks = 0;   // free rest nodes treated as obstacles because arrivals would overfill them
  std::int64_t moves = 0;        // mover streaming moves
  std::int64_t erosions = 0;     // static nodes loosened by a mover that did not stop (erosion)
  std::int64_t unsupported = 0;  // bulk nodes that left the bulk because a loosened node supported them
  std::int64_t runner_stops = 0;  // runners (ErosionRelease::run) stopped at the first obstacle they met

  // The events of two runs together (an ensemble's, member by member).
  Counters& operator+=(const Counters& other) {
    for (auto field : kFields) this->*field += other.*field;
    return *this;
  }
  // The events between two readings of one member's counters (later minus earlier), e.g. the steady window's.
  friend Counters operator-(const Counters& later, const Counters& earlier) {
    Counters d;
    for (auto field : kFields) d.*field = later.*field - earlier.*field;
    return d;
  }
  static constexpr std::int64_t Counters::*kFields[] = {&Counters::injected,
                                                        &Counters::injection_blocked,
                                                        &Counters::lost,
                                                        &Counters::injected_up,
                                                        &Counters::injection_blocked_up,
                                                        &Counters::lost_up,
                                                        &Counters::elastic,
                                                        &Counters::dissipative,
                                                        &Counters::friction_stops,
                                                        &Counters::reflections,
                                                        &Counters::forced_stops,
                                                        &Counters::full_marks,
                                                        &Counters::moves,
                                                        &Counters::erosions,
                                                        &Counters::unsupported,
                                                        &Counters::runner_stops};
};
static_assert(sizeof(Counters) ==
                  sizeof(Counters::kFields) / sizeof(Counters::kFields[0]) * sizeof(std::int64_t),
              "a new Counters field must join Counters::kFields");

}  // namespace silofill::lattice
