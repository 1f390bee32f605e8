// A fixture shared by the node-rule tests: the centre node (2, 2) of a 5 x 5 grid with `movers` (those in `up`
// of species up) and `rest` particles, and static neighbours (one rest particle each, species up where
// `obstacles_up` has the bit) in the directions of `obstacles`; `walls` makes those neighbours vessel nodes.
#pragma once

#include "silofill/lattice/grid.hpp"

namespace silofill::lattice::testing {

inline NodeIndex centre_node(Grid& g, int movers, int up, int rest, int obstacles, int obstacles_up,
                             int walls = 0) {
  const NodeIndex c = g.index(2, 2);
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) g[g.index(i, j)] = Node{};
  for (int k = 0; k < 6; ++k) {
    Node& nb = g[g.neighbour(c, k)];
    if (walls & (1 << k)) {
      nb.flags = kWall | kBulk | kConnected;
    } else if (obstacles & (1 << k)) {
      nb.rest = 1;
      nb.rest_up = static_cast<std::uint8_t>((obstacles_up >> k) & 1);
      nb.flags = kBulk | kConnected;
    }
  }
  Node& n = g[c];
  n.movers = static_cast<std::uint8_t>(movers);
  n.movers_up = static_cast<std::uint8_t>(up);
  n.rest = static_cast<std::uint8_t>(rest);
  return c;
}

}  // namespace silofill::lattice::testing
