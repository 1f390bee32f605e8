// Erosion's bookkeeping (physics.md §1.4.5; the rule itself is in effects/erosion.hpp and obstacles.hpp).
// Once per step, after the node rules, every node loosened during the step leaves the bulk for good: its
// column's top comes down when it was the top, it joins the active list (its grains now feel gravity), and
// with ErosionSpread::unsupported the bulk nodes above it that nothing else holds up leave the bulk too
// (upward, as far as it goes), so the bulk set stays the one a full bottom-up support sweep would find.
// At the start of each step expire_loose ends the loosening that LooseUntil says is over; such a node is an
// ordinary non-bulk rest node again, and the support sweep of the same step may make it bulk.
#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {

void Silo::left_bulk(NodeIndex n) {
  const auto column = static_cast<std::size_t>(grid_.column(n));
  if (grid_.row(n) == top_[column]) {
    int j = top_[column];
    while (j > 0 && !grid_[grid_.index(static_cast<int>(column), j)].is(kBulk)) --j;
    top_sum_ += j - top_[column];
    top_[column] = j;
  }
  activate(n);
}

void Silo::finish_erosion() {
  const bool spread = rules_.params.erosion_spread == ErosionSpread::unsupported;
  const bool timed = rules_.params.loose_until != LooseUntil::stop;
  for (NodeIndex n : loosened_) {
    if (timed) loose_.push_back({n, step_});
    left_bulk(n);
    if (!spread) continue;
    work_.clear();
    work_.push_back(n);
    while (!work_.empty()) {
      const NodeIndex below = work_.back();
      work_.pop_back();
      for (Direction up : {Direction::NW, Direction::NE}) {
        const NodeIndex m = grid_.neighbour(below, up);
        if (!grid_.inside(m)) continue;
        Node& node = grid_[m];
        if (!node.is(kBulk) || node.is(kWall) || held_up(m)) continue;
        // Seen bulk by the step's records before and after the rules: its grains leave the record here.
        if (two_species()) deposits_.add(grid_.column(m), -node.rest, -node.rest_up);
        node.flags = static_cast<std::uint8_t>(node.flags & ~(kBulk | kConnected));
        ++counters_.unsupported;
        left_bulk(m);
        work_.push_back(m);
      }
    }
  }
  loosened_.clear();
}

std::uint8_t Silo::open_channels(NodeIndex n) const {
  std::uint8_t open = 0;
  for (int k : {0, 3, 4, 5})
    if (const NodeIndex t = grid_.neighbour(n, k); grid_.inside(t) && !grid_[t].obstacle())
      open = static_cast<std::uint8_t>(open | (1u << k));
  return open;
}

void Silo::expire_loose() {
  const LooseUntil until = rules_.params.loose_until;
  if (until == LooseUntil::stop) {
    // Loose until a friction stop (obstacles.hpp) or until it empties: an empty node has nothing to loosen.
    for (NodeIndex n : active_)
      if (Node& node = grid_[n]; node.is(kLoose) && node.rest == 0)
        node.flags = static_cast<std::uint8_t>(node.flags & ~(kLoose | kHeld));
    return;
  }
  const auto lasts = until == LooseUntil::sweep ? 1u : static_cast<std::uint32_t>(rules_.params.loose_steps);
  while (!loose_.empty() && step_ - loose_.front().since >= lasts) {
    Node& node = grid_[loose_.front().node];
    node.flags = static_cast<std::uint8_t>(node.flags & ~(kLoose | kHeld));
    loose_.pop_front();
  }
}

}  // namespace silofill::lattice
