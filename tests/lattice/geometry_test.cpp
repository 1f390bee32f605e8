// The neighbour table against the unit vectors, over every direction and both row parities.
#include "silofill/lattice/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace silofill::lattice {
namespace {

TEST(Geometry, NeighbourOffsetsMatchUnitVectors) {
  for (int j = -3; j <= 4; ++j)
    for (int i = -2; i <= 2; ++i)
      for (int k = 0; k < kDirections; ++k) {
        const Direction d = static_cast<Direction>(k);
        const Offset o = neighbour_offset(d, j);
        const Vec2 a = node_position(i, j), b = node_position(i + o.di, j + o.dj);
        const Vec2 c = unit_vector(d);
        EXPECT_NEAR(b.x - a.x, c.x, 1e-15) << "i=" << i << " j=" << j << " k=" << k;
        EXPECT_NEAR(b.y - a.y, c.y, 1e-15);
        EXPECT_NEAR(c.x, std::cos(k * std::numbers::pi / 3), 1e-15);
        EXPECT_NEAR(c.y, std::sin(k * std::numbers::pi / 3), 1e-15);
      }
}

TEST(Geometry, OppositeStepReturnsHome) {
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < kDirections; ++k) {
      const Direction d = static_cast<Direction>(k);
      EXPECT_EQ(opposite(opposite(d)), d);
      const Offset go = neighbour_offset(d, j);
      const Offset back = neighbour_offset(opposite(d), j + go.dj);
      EXPECT_EQ(go.di + back.di, 0);
      EXPECT_EQ(go.dj + back.dj, 0);
    }
}

TEST(Geometry, MomentumOfAllSixDirectionsCancels) {
  double px = 0, py = 0;
  for (int k = 0; k < kDirections; ++k) {
    px += unit_vector(static_cast<Direction>(k)).x;
    py += unit_vector(static_cast<Direction>(k)).y;
  }
  EXPECT_EQ(px, 0.0);
  EXPECT_EQ(py, 0.0);
  EXPECT_EQ(horizontal_velocity(Direction::W), -1.0);
  EXPECT_EQ(horizontal_velocity(Direction::SW), -0.5);
}

}  // namespace
}  // namespace silofill::lattice
