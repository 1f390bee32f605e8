#include "silofill/lattice/snapshot.hpp"

#include <algorithm>
#include <bit>

#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {
namespace {

template <class Classify>
std::vector<std::uint8_t> cells_of(const Silo& silo, Classify classify) {
  const Grid& grid = silo.grid();
  int highest = 0;
  for (int j = 1; j <= grid.rows(); ++j)
    for (int i = 0; i < grid.columns(); ++i)
      if (grid[grid.index(i, j)].particles() > 0) highest = j;
  const int rows = std::min(grid.rows(), highest + 4);
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(rows) * static_cast<std::size_t>(grid.columns()),
                                  0);
  for (int j = 1; j <= rows; ++j)
    for (int i = 0; i < grid.columns(); ++i)
      cells[static_cast<std::size_t>((j - 1) * grid.columns() + i)] = classify(grid[grid.index(i, j)]);
  return cells;
}

}  // namespace

std::vector<std::uint8_t> snapshot_cells(const Silo& silo) {
  return cells_of(silo, [](const Node& node) -> std::uint8_t {
    if (node.movers) return 2;
    if (node.is(kBulk) && node.rest > 0) return 1;
    if (node.rest > 0) return 3;
    return 0;
  });
}

std::vector<std::uint8_t> species_snapshot_cells(const Silo& silo) {
  return cells_of(silo, [](const Node& node) -> std::uint8_t {
    const int all = node.particles();
    if (all == 0) return kEmptyCell;
    const int up = std::popcount(static_cast<unsigned>(node.movers_up)) + node.rest_up;
    if (2 * up > all) return kUpMajority;
    if (2 * up < all) return kDnMajority;
    return kTied;
  });
}

}  // namespace silofill::lattice
