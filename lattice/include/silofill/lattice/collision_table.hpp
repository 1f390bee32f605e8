// Mover-mover collisions (physics.md §1.4.5) as a table over the 64 channel masks. A configuration collides
// when another configuration with the same number of movers and the same momentum exists (for FHP-I only
// head-on pairs and symmetric triples). With probability epsilon the outcome is elastic (one of those
// configurations, uniformly); otherwise it is dissipative: the movers of a zero-momentum sub-configuration
// stop, so that the momentum of the movers left equals the momentum before (for pairs and triples, all stop).
#pragma once

#include <array>
#include <cstdint>

#include "silofill/lattice/lattice_params.hpp"

namespace silofill::lattice {

// Momentum of a channel mask in integer units: c_k = (mx/2, my sqrt(3)/2).
struct Momentum {
  int mx = 0, my = 0;
  bool operator==(const Momentum&) const = default;
};
Momentum momentum_of(std::uint8_t mask);

struct CollisionOutcomes {
  std::uint8_t elastic_count = 0;
  std::array<std::uint8_t, 8> elastic{};  // resulting masks
  std::uint8_t dissipative_count = 0;
  std::array<std::uint8_t, 8> keep{};  // movers that keep moving (subset of the mask)
};

class CollisionTable {
 public:
  explicit CollisionTable(CollisionSet set);
  bool collides(std::uint8_t mask) const { return outcomes_[mask].elastic_count > 0; }
  const CollisionOutcomes& operator[](std::uint8_t mask) const { return outcomes_[mask]; }

 private:
  std::array<CollisionOutcomes, 64> outcomes_{};
};

// Rotates every channel of a mask by r steps of 60 degrees counter-clockwise.
constexpr std::uint8_t rotate_mask(std::uint8_t mask, int r) {
  r = ((r % 6) + 6) % 6;
  return static_cast<std::uint8_t>(((mask << r) | (mask >> (6 - r))) & 0x3f);
}

}  // namespace silofill::lattice
