// Erosion (physics.md §1.4.5, the second half of the friction rule of the paper's Fig. 1b): a mover that
// meets a static node and does not stop there (probability 1 - mu_ab) loosens it — "its momentum is conserved
// and the node is not considered to belong any longer to the static phase". The node loses its bulk and
// wall-connected status at once (it is no longer an obstacle this step), and is marked kLoose, so that the
// support sweep and the connectivity leave it out of the static phase until LooseUntil says otherwise. Its
// grains then feel gravity like any non-static grain. What the mover does (ErosionMover) is decided by the
// obstacle rule (obstacles.hpp); the step's bookkeeping — the column tops, the bulk the node alone supported,
// the active list — is done once per step by Silo::finish_erosion (erosion.cpp).
// With LooseNode::obstacle the node is also marked kHeld: an obstacle to other movers while it is loose.
// Runners (ErosionRelease::run, gravity.hpp and obstacles.hpp) mature here.
#pragma once

#include <vector>

#include "silofill/lattice/deposits.hpp"
#include "silofill/lattice/grid.hpp"
#include "silofill/lattice/random.hpp"
#include "silofill/lattice/rules.hpp"

namespace silofill::lattice::effects {

// What a mover can loosen: a bulk or wall-connected node — never the vessel, nor a free node that is an
// obstacle this step only because arrivals would overfill it — and with ErosionReach::exposed only one on
// which no static grain rests (its NW and NE neighbours are not static, the vessel aside).
inline bool erodible(const Grid& grid, NodeIndex at, const Node& n, ErosionReach reach) {
  if ((n.flags & (kWall | kFull)) != 0 || (n.flags & (kBulk | kConnected)) == 0) return false;
  if (reach == ErosionReach::any) return true;
  for (Direction up : {Direction::NW, Direction::NE}) {
    const NodeIndex m = grid.neighbour(at, up);
    if (!grid.inside(m)) continue;
    const std::uint8_t f = grid[m].flags;
    if ((f & kWall) == 0 && (f & (kBulk | kConnected)) != 0) return false;
  }
  return true;
}

// Takes `hit` (node `at`) out of the static phase and queues it. A bulk node's grains leave the record of
// what is bulk (two species, `deposits`) here when the node is inactive; an active one is accounted for by
// the step's record of its active bulk nodes, which sees it bulk before the rules and not after.
inline void loosen(const Grid& grid, NodeIndex at, Node& hit, std::vector<NodeIndex>& loosened,
                   Deposits* deposits, Counters& counters, bool held) {
  if (deposits != nullptr && hit.is(kBulk) && !hit.is(kActive))
    deposits->add(grid.column(at), -hit.rest, -hit.rest_up);
  const auto mark = static_cast<std::uint8_t>(held ? (kLoose | kHeld) : kLoose);
  hit.flags = static_cast<std::uint8_t>((hit.flags & ~(kBulk | kConnected)) | mark);
  loosened.push_back(at);
  ++counters.erosions;
}

// Each runner of the node matures (becomes an ordinary mover) with probability run_mature.
inline void mature_runners(Node& n, RandomStream& rng, const Rules& rules) {
  for (int k = 0; k < 6 && n.runners != 0; ++k)
    if ((n.runners & (1u << k)) && rng.bernoulli(rules.run_mature))
      n.runners = static_cast<std::uint8_t>(n.runners & ~(1u << k));
}

}  // namespace silofill::lattice::effects
