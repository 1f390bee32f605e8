// The silo as a grid of nodes (physics.md §1.2): interior columns i = 0..columns-1, rows j = 1..rows, a floor
// row j = 0 and a wall column at i = -1 (the far wall, x = 0) and i = columns (the pouring wall, x = L).
// The top is open: rows are added as the pile rises, and a particle that leaves the allocated rows is lost.
// Nodes are stored row by row; growing upward appends, so node indices never change.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "silofill/lattice/geometry.hpp"
#include "silofill/lattice/node.hpp"

namespace silofill::lattice {

using NodeIndex = std::uint32_t;

class Grid {
 public:
  Grid(int columns, int rows);

  int columns() const { return columns_; }
  int rows() const { return rows_; }  // interior rows 1..rows
  NodeIndex index(int i, int j) const { return static_cast<NodeIndex>(j * stride_ + i + 1); }
  int column(NodeIndex n) const { return static_cast<int>(n % stride_) - 1; }
  int row(NodeIndex n) const { return static_cast<int>(n / stride_); }
  bool inside(NodeIndex n) const { return n < nodes_.size(); }

  // The neighbour in direction d; may be past the allocated rows (check inside()).
  NodeIndex neighbour(NodeIndex n, Direction d) const {
    return static_cast<NodeIndex>(static_cast<std::int64_t>(n) + delta_[row(n) & 1][static_cast<int>(d)]);
  }
  NodeIndex neighbour(NodeIndex n, int k) const { return neighbour(n, static_cast<Direction>(k)); }

  Node& operator[](NodeIndex n) { return nodes_[n]; }
  const Node& operator[](NodeIndex n) const { return nodes_[n]; }

  // Adds empty rows (with their wall nodes) until there are at least `rows` interior rows.
  void ensure_rows(int rows);

 private:
  int columns_;
  int rows_ = 0;
  int stride_;
  std::array<std::array<std::int64_t, kDirections>, 2> delta_{};
  std::vector<Node> nodes_;
};

}  // namespace silofill::lattice
