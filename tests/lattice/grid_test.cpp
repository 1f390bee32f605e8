// The grid's row and column of a node index against their definition (index = row * (columns + 2) + column
// + 1): every index below 2^16 and a spread of indices up to 2^32 - 1, for widths from the smallest silo to
// far beyond any run's; and the neighbour of every node against the offsets of its row's parity.
#include "silofill/lattice/grid.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace silofill::lattice {
namespace {

TEST(Grid, RowAndColumnEqualTheDivideForEveryIndex) {
  for (int columns : {1, 2, 24, 98, 198, 398, 1598, 65534, 1000000}) {
    const Grid g(columns, 1);
    const auto stride = static_cast<std::uint64_t>(columns + 2);
    auto check = [&](std::uint64_t n) {
      const auto i = static_cast<NodeIndex>(n);
      ASSERT_EQ(g.row(i), static_cast<int>(n / stride)) << "columns " << columns << " n " << n;
      ASSERT_EQ(g.column(i), static_cast<int>(n % stride) - 1) << "columns " << columns << " n " << n;
    };
    for (std::uint64_t n = 0; n < (1u << 16); ++n) check(n);
    for (std::uint64_t n = UINT32_MAX; n > (1u << 16); n -= 40503) check(n);
    check(UINT32_MAX);
  }
}

TEST(Grid, NeighbourOfAnIndexMatchesTheRowParity) {
  const Grid g(10, 4);
  for (int j = 1; j <= 4; ++j)
    for (int i = 0; i < 10; ++i) {
      const NodeIndex n = g.index(i, j);
      for (int k = 0; k < kDirections; ++k) {
        const Offset o = neighbour_offset(static_cast<Direction>(k), j & 1);
        EXPECT_EQ(g.neighbour(n, k), g.index(i + o.di, j + o.dj)) << i << "," << j << " k " << k;
        EXPECT_EQ(Grid::along(n, g.offsets(n), k), g.neighbour(n, k));
      }
    }
}

}  // namespace
}  // namespace silofill::lattice
