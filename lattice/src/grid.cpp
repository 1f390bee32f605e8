#include "silofill/lattice/grid.hpp"

namespace silofill::lattice {

Grid::Grid(int columns, int rows)
    : columns_(columns),
      stride_(columns + 2),
      magic_(~std::uint64_t{0} / static_cast<std::uint64_t>(columns + 2) + 1) {
  for (int parity = 0; parity < 2; ++parity)
    for (int k = 0; k < kDirections; ++k) {
      const Offset o = neighbour_offset(static_cast<Direction>(k), parity);
      delta_[parity][k] = static_cast<std::int64_t>(o.dj) * stride_ + o.di;
    }
  nodes_.assign(static_cast<std::size_t>(stride_), Node{});  // the floor row
  for (Node& n : nodes_) n.flags = kWall | kBulk | kConnected;
  size_ = nodes_.size();
  ensure_rows(rows);
}

void Grid::ensure_rows(int rows) {
  while (rows_ < rows) {
    ++rows_;
    const std::size_t first = nodes_.size();
    nodes_.resize(first + static_cast<std::size_t>(stride_));
    for (std::size_t side : {first, first + static_cast<std::size_t>(stride_) - 1})
      nodes_[side].flags = kWall | kBulk | kConnected;
    size_ = nodes_.size();
  }
}

}  // namespace silofill::lattice
