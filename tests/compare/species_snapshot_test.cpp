#include "silofill/compare/species_snapshot.hpp"

#include <gtest/gtest.h>

#include "silofill/lattice/geometry.hpp"
#include "silofill/lattice/snapshot.hpp"

namespace silofill::compare {
namespace {

// Two rows of four columns: every category once or more, the odd row shifted by half a column.
TEST(SpeciesSnapshot, EveryOccupiedNodeIsDrawnInItsSpeciesSeries) {
  using namespace silofill::lattice;
  const std::vector<std::uint8_t> cells{kUpMajority, kDnMajority, kTied,       kEmptyCell,    // row 0
                                        kEmptyCell,  kUpMajority, kUpMajority, kDnMajority};  // row 1
  const Figure f = species_snapshot_figure(cells, 4, "t");
  ASSERT_EQ(f.panels.size(), 1u);
  const auto& s = f.panels[0].series;
  ASSERT_EQ(s.size(), 3u);  // dn, up, tied
  EXPECT_EQ(s[0].x, (std::vector<double>{1.0, 3.5}));
  EXPECT_EQ(s[1].x, (std::vector<double>{0.0, 1.5, 2.5}));
  EXPECT_EQ(s[2].x, (std::vector<double>{2.0}));
  EXPECT_EQ(s[1].y, (std::vector<double>{0.0, kRowHeight, kRowHeight}));
  EXPECT_EQ(f.title, "t");
  // A small silo gets the smallest figure; a wide one is capped.
  EXPECT_EQ(f.width, 500);
  EXPECT_EQ(f.height, 400);
  EXPECT_EQ(species_snapshot_figure(std::vector<std::uint8_t>(4000, kTied), 1000, "w").width, 2000);
  EXPECT_EQ(species_snapshot_figure(cells, 200, "x", 6).width, 1200);
}

}  // namespace
}  // namespace silofill::compare
