// What R counts, held against the paper (compare/src/r_definitions.hpp): each definition's v = J/R_def =
// v0 - a/x (horizontal and along the surface) and R_def = b x + c, on profiles made with known values.
#include "r_definitions.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace silofill::compare {
namespace {

// R = 0.01 (x + 5) (so c/b = 5), R_moving = R/2, J = R (0.4 - 2/x), theta = 0.9 rad everywhere.
lattice::EnsembleProfiles profiles() {
  lattice::EnsembleProfiles e;
  for (int b = 0; b < 200; ++b) {
    const double x = b + 0.5, R = 0.01 * (x + 5);
    e.x.push_back(x);
    e.R.push_back(R);
    e.R_err.push_back(0.01 * R);
    e.R_moving.push_back(R / 2);
    e.R_moving_err.push_back(0.005 * R);
    e.J.push_back(R * (0.4 - 2 / x));
    e.J_err.push_back(1e-4);
    e.theta.push_back(0.9);
  }
  return e;
}

TEST(RDefinitions, RecoverEachDefinitionsSpeedProfileAndOffset) {
  const std::vector<RDefinition> d = r_definitions(profiles(), 20, 180);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_TRUE(d[0].note.empty()) << d[0].note;
  EXPECT_NEAR(d[0].v0.value, 0.4, 1e-9);
  EXPECT_NEAR(d[0].a.value, 2.0, 1e-7);
  EXPECT_NEAR(d[1].v0.value, 0.8, 1e-9);  // half the grains carry the same flux
  EXPECT_NEAR(d[1].a.value, 4.0, 1e-7);
  EXPECT_NEAR(d[0].v0_along.value, 0.4 / std::cos(0.9), 1e-9);
  EXPECT_NEAR(d[1].a_along.value, 4.0 / std::cos(0.9), 1e-7);
  EXPECT_NEAR(d[0].offset.value, 5.0, 1e-7);
  EXPECT_NEAR(d[1].offset.value, 5.0, 1e-7);
  EXPECT_GT(d[0].proportional_chi2_per_dof, 10);  // R = b x misses the offset by far more than 1 %
}

TEST(RDefinitions, NoMoversCountedNoRows) {
  lattice::EnsembleProfiles e = profiles();
  e.R_moving.clear();
  EXPECT_TRUE(r_definitions(e, 20, 180).empty());
}

TEST(RDefinitions, AWindowWithoutDataIsANoteNotACrash) {
  const std::vector<RDefinition> d = r_definitions(profiles(), 500, 600);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_FALSE(d[0].note.empty());
  EXPECT_TRUE(std::isnan(d[0].v0.value));
}

}  // namespace
}  // namespace silofill::compare
