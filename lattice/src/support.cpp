// Support (physics.md §1.4.2): a node with rest particles is bulk if it is next to a side wall (WallSupport::
// sides only) or if its lower neighbours support it — one of SW, SE
// (Support::one) or both (Support::both). Walls count as bulk. Without erosion bulk is permanent, so instead
// of a bottom-up sweep over the whole silo each step the engine checks the non-bulk rest nodes of the active
// list and propagates upward from every node that becomes bulk: the same set the full sweep would find. With
// erosion a node leaves the bulk only through Silo::left_bulk (erosion.cpp), which takes the bulk it alone
// held up with it (ErosionSpread::unsupported), so the set stays the full sweep's; a loosened node (kLoose)
// is not bulk whatever holds it up.
#include <algorithm>

#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {
namespace {

// A node below supports when it is bulk; with WallSupport::floor a side-wall node does not.
bool supports(const Grid& grid, NodeIndex below, WallSupport walls) {
  const Node& node = grid[below];
  if (!node.is(kBulk)) return false;
  return walls != WallSupport::floor || !node.is(kWall) || grid.row(below) == 0;
}

bool held_up_from_below(const Grid& grid, NodeIndex n, Support rule, WallSupport walls) {
  if (walls == WallSupport::sides &&
      (grid[grid.neighbour(n, Direction::W)].is(kWall) || grid[grid.neighbour(n, Direction::E)].is(kWall)))
    return true;
  const bool sw = supports(grid, grid.neighbour(n, Direction::SW), walls);
  const bool se = supports(grid, grid.neighbour(n, Direction::SE), walls);
  return rule == Support::one ? (sw || se) : (sw && se);
}

// A rest node that is not static yet (and not loosened by erosion) becomes bulk when it is held up.
bool supported(const Grid& grid, NodeIndex n, Support rule, WallSupport walls) {
  const Node& node = grid[n];
  if (node.rest == 0 || (node.flags & (kBulk | kWall | kLoose)) != 0) return false;
  return held_up_from_below(grid, n, rule, walls);
}

}  // namespace

bool Silo::held_up(NodeIndex n) const {
  return held_up_from_below(grid_, n, rules_.params.support, rules_.params.wall_support);
}

void Silo::make_bulk(NodeIndex n) {
  Node& node = grid_[n];
  node.flags = static_cast<std::uint8_t>(node.flags | kBulk | kConnected);
  const auto column = static_cast<std::size_t>(grid_.column(n));
  // Once per new bulk node, not per node and step: the record of Phi(x) for two species.
  if (two_species()) deposits_.add(static_cast<int>(column), node.rest, node.rest_up);
  const int row = grid_.row(n);
  if (row > top_[column]) {
    top_sum_ += row - top_[column];
    top_[column] = row;
    highest_top_ = std::max(highest_top_, row);
  }
}

void Silo::update_support() {
  work_.clear();
  for (NodeIndex n : active_)
    if (supported(grid_, n, rules_.params.support, rules_.params.wall_support)) work_.push_back(n);
  while (!work_.empty()) {
    const NodeIndex n = work_.back();
    work_.pop_back();
    if (grid_[n].is(kBulk)) continue;
    make_bulk(n);
    for (Direction up : {Direction::NW, Direction::NE}) {
      const NodeIndex above = grid_.neighbour(n, up);
      if (grid_.inside(above) && supported(grid_, above, rules_.params.support, rules_.params.wall_support))
        work_.push_back(above);
    }
  }
  grow_if_needed();
}

}  // namespace silofill::lattice
