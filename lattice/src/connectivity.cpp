// Wall connectivity (physics.md §1.4.3): rest nodes in a 6-neighbour cluster of rest nodes that touches the
// vessel or the bulk are wall-connected; such a cluster can take momentum away through force chains, so a
// mover hitting it meets an obstacle. Bulk nodes are always connected; only the non-bulk rest nodes of the
// active list need a flood fill, started from those that touch a bulk or wall node. A node loosened by
// erosion (kLoose) is out of the static phase: never connected while it is loose.
#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {

void Silo::update_connectivity() {
  work_.clear();
  for (NodeIndex n : active_) {
    Node& node = grid_[n];
    if (node.is(kBulk)) continue;
    node.flags = static_cast<std::uint8_t>(node.flags & ~kConnected);
  }
  for (NodeIndex n : active_) {
    const Node& node = grid_[n];
    if (node.is(kBulk) || node.is(kLoose) || node.rest == 0) continue;
    for (int k = 0; k < kDirections; ++k)
      if (const NodeIndex m = grid_.neighbour(n, k); grid_.inside(m) && grid_[m].is(kBulk)) {
        work_.push_back(n);
        break;
      }
  }
  while (!work_.empty()) {
    const NodeIndex n = work_.back();
    work_.pop_back();
    Node& node = grid_[n];
    if (node.is(kConnected)) continue;
    node.flags = static_cast<std::uint8_t>(node.flags | kConnected);
    for (int k = 0; k < kDirections; ++k) {
      const NodeIndex m = grid_.neighbour(n, k);
      if (!grid_.inside(m)) continue;
      const Node& other = grid_[m];
      if (other.rest > 0 && !other.is(kConnected) && !other.is(kLoose) && other.is(kActive))
        work_.push_back(m);
    }
  }
}

}  // namespace silofill::lattice
