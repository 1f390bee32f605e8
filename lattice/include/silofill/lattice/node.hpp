// The state of one lattice node (physics.md §1.3): six moving channels with FHP exclusion, a count of rest
// particles, and each particle's species (bit set = species `up`; a one-species run never sets one), plus
// the flags the rules read.
#pragma once

#include <bit>
#include <cstdint>

namespace silofill::lattice {

inline constexpr int kNodeCapacity = 6;  // particles per node in all [PAPER]

enum NodeFlag : std::uint8_t {
  kWall = 1u << 0,       // a vessel node (side walls and floor): never holds particles
  kBulk = 1u << 1,       // rest particles supported from below (walls count as bulk)
  kConnected = 1u << 2,  // in a cluster of rest nodes touching the vessel (bulk implies connected)
  kActive = 1u << 3,     // in the engine's active list
  kFull = 1u << 4,       // this step: a free rest node that arrivals would overfill, treated as an obstacle
  kLoose = 1u << 5,      // loosened by erosion: out of the static phase (no support, no connectivity) for now
  kHeld = 1u << 6,       // a loosened node that stays an obstacle to other movers (LooseNode::obstacle)
};

struct Node {
  std::uint8_t movers = 0;     // bit k: a mover in direction k
  std::uint8_t movers_up = 0;  // bit k: the mover in channel k is of species up
  std::uint8_t rest = 0;       // rest particles
  std::uint8_t rest_up = 0;    // rest particles of species up
  std::uint8_t flags = 0;
  // Bit k: the mover in channel k is a runner (ErosionRelease::run) that has not matured yet.
  std::uint8_t runners = 0;
  // Streaming's scratch (streaming.cpp): the movers (and runners) arriving in this step, zero between
  // steps. Kept in the node rather than in arrays beside the grid: streaming reads each target's node
  // anyway, and a second array meant a second cache line per target (a fifth of the streaming's time).
  // Before streaming, the step's check for overfilled rest nodes counts a target's arrivals in `incoming`
  // (silo_step.cpp) and zeroes it again.
  std::uint8_t incoming = 0, incoming_runners = 0;

  int mover_count() const { return std::popcount(movers); }
  int particles() const { return mover_count() + rest; }
  bool is(NodeFlag f) const { return (flags & f) != 0; }
  bool obstacle() const { return (flags & (kWall | kBulk | kConnected | kFull | kHeld)) != 0; }
};

}  // namespace silofill::lattice
