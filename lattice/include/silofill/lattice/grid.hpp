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
  int column(NodeIndex n) const { return static_cast<int>(n - static_cast<NodeIndex>(row(n)) * stride_) - 1; }
  // n / stride_ by a multiplication (a division instruction here was a tenth of the streaming's time): with
  // magic_ = ceil(2^64 / stride_), n / stride_ is the high 64 bits of magic_ n, exact for every 32-bit n
  // (Lemire, Kaser and Kurz 2019), computed in two 32 x 32 -> 64 products.
  int row(NodeIndex n) const {
    const std::uint64_t hi = magic_ >> 32, lo = magic_ & 0xffffffffu;
    return static_cast<int>((hi * n + ((lo * n) >> 32)) >> 32);
  }
  // Against a count kept beside the nodes: nodes_.size() is a division by sizeof(Node) = 6 at every call.
  bool inside(NodeIndex n) const { return n < size_; }

  // The neighbour in direction d; may be past the allocated rows (check inside()).
  NodeIndex neighbour(NodeIndex n, Direction d) const {
    return static_cast<NodeIndex>(static_cast<std::int64_t>(n) + delta_[row(n) & 1][static_cast<int>(d)]);
  }
  NodeIndex neighbour(NodeIndex n, int k) const { return neighbour(n, static_cast<Direction>(k)); }
  // The six index offsets of n's row (n + offsets(n)[k] == neighbour(n, k)), for a loop over one node's
  // directions: the node stores in between are byte stores, which may alias the grid's own members, so the
  // compiler recomputes neighbour()'s row parity after each one unless the loop holds the offsets itself.
  using Offsets = std::array<std::int64_t, kDirections>;
  const Offsets& offsets(NodeIndex n) const { return delta_[row(n) & 1]; }
  // The neighbour of n in direction k from n's offsets (offsets(n)).
  static NodeIndex along(NodeIndex n, const Offsets& o, int k) {
    return static_cast<NodeIndex>(static_cast<std::int64_t>(n) + o[static_cast<std::size_t>(k)]);
  }

  Node& operator[](NodeIndex n) { return nodes_[n]; }
  const Node& operator[](NodeIndex n) const { return nodes_[n]; }

  // Adds empty rows (with their wall nodes) until there are at least `rows` interior rows.
  void ensure_rows(int rows);

 private:
  int columns_;
  int rows_ = 0;
  int stride_;
  std::uint64_t magic_;  // ceil(2^64 / stride_), row()
  std::array<std::array<std::int64_t, kDirections>, 2> delta_{};
  std::vector<Node> nodes_;
  std::size_t size_ = 0;  // nodes_.size()
};

}  // namespace silofill::lattice
