// Erosion (physics.md §1.4.5, the second half of the friction rule of the paper's Fig. 1b): a mover that
// meets a static node and does not stop there (probability 1 - mu_ab) loosens it — "its momentum is conserved
// and the node is not considered to belong any longer to the static phase". The node loses its bulk and
// wall-connected status at once (it is no longer an obstacle this step), and is marked kLoose, so that the
// support sweep and the connectivity leave it out of the static phase until LooseUntil says otherwise. Its
// grains then feel gravity like any non-static grain. What the mover does (ErosionMover) is decided by the
// obstacle rule (obstacles.hpp); the step's bookkeeping — the column tops, the bulk the node alone supported,
// the active list — is done once per step by Silo::finish_erosion (erosion.cpp).
#pragma once

#include <vector>

#include "silofill/lattice/deposits.hpp"
#include "silofill/lattice/grid.hpp"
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
                   Deposits* deposits, Counters& counters) {
  if (deposits != nullptr && hit.is(kBulk) && !hit.is(kActive))
    deposits->add(grid.column(at), -hit.rest, -hit.rest_up);
  hit.flags = static_cast<std::uint8_t>((hit.flags & ~(kBulk | kConnected)) | kLoose);
  loosened.push_back(at);
  ++counters.erosions;
}

}  // namespace silofill::lattice::effects
