// Solving a measured curve for a target value: exact on a straight line and a monotone curve through its
// points, the error propagated from the curve's and the target's, a target the curve does not reach reported.
#include "silofill/compare/curve_root.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace silofill::compare {
namespace {

TEST(CurveRoot, StraightLineGivesTheExactRootAndTheErrorOverTheSlope) {
  // theta = 40 + 60 mu, unsorted points, errors 0.5 degrees: mu* = 0.25 for 55 degrees.
  const std::vector<double> mu{0.3, 0.1, 0.2, 0.4}, theta{58, 46, 52, 64}, err{0.5, 0.5, 0.5, 0.5};
  const CurveRoot r = curve_root(mu, theta, err, 55.0);
  ASSERT_TRUE(r.found) << r.why;
  EXPECT_NEAR(r.x, 0.25, 1e-10);
  EXPECT_NEAR(r.slope, 60.0, 1e-9);
  EXPECT_NEAR(r.x_err, 0.5 / 60.0, 1e-12);
  // A target with its own error: the two add in quadrature.
  EXPECT_NEAR(curve_root(mu, theta, err, 55.0, 1.2).x_err, std::hypot(0.5, 1.2) / 60.0, 1e-12);
}

TEST(CurveRoot, MonotoneCurvePassesThroughItsPointsAndFindsTheRootBetweenThem) {
  // y = sqrt(x) sampled at 6 points: the root for a measured value is the point itself, and between points
  // the interpolant is within the curve's own deviation from its chords.
  std::vector<double> x, y, e(6, 0.01);
  for (double v : {0.04, 0.16, 0.36, 0.64, 1.0, 1.44}) {
    x.push_back(v);
    y.push_back(std::sqrt(v));
  }
  EXPECT_NEAR(curve_root(x, y, e, 0.6).x, 0.36, 1e-10);
  const CurveRoot r = curve_root(x, y, e, 0.9);
  ASSERT_TRUE(r.found);
  EXPECT_GT(r.x, 0.64);
  EXPECT_LT(r.x, 1.0);
  EXPECT_NEAR(r.x, 0.81, 0.01);
  EXPECT_NEAR(curve_value(x, y, e, 0.36).y, 0.6, 1e-12);
  EXPECT_TRUE(std::isnan(curve_value(x, y, e, 2.0).y));
}

TEST(CurveRoot, ATargetOutsideTheCurveIsReportedNotGuessed) {
  const std::vector<double> mu{0.1, 0.2, 0.3}, theta{46, 52, 58}, err{0.5, 0.5, 0.5};
  const CurveRoot r = curve_root(mu, theta, err, 60.0);
  EXPECT_FALSE(r.found);
  EXPECT_TRUE(std::isnan(r.x));
  EXPECT_NE(r.why.find("does not reach"), std::string::npos) << r.why;
  EXPECT_THROW(curve_root({0.1}, {46}, {0.5}, 46.0), std::invalid_argument);
  EXPECT_THROW(curve_root({0.1, 0.1}, {46, 47}, {0.5, 0.5}, 46.5), std::invalid_argument);
}

}  // namespace
}  // namespace silofill::compare
