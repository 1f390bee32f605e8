#include "silofill/compare/error_time.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

using silofill::compare::ErrorLaw;
using silofill::compare::fit_error_law;
using silofill::compare::law_error;
using silofill::compare::law_seconds;
using silofill::compare::Measurement;
using silofill::compare::systematic_shift;

TEST(ErrorTime, ExactInverseSquareRootLawIsRecovered) {
  const std::vector<double> t{1, 2, 4, 8, 16};
  std::vector<double> se;
  for (double x : t) se.push_back(3.0 / std::sqrt(x));
  const ErrorLaw law = fit_error_law(t, se);
  EXPECT_EQ(law.points, 5);
  EXPECT_NEAR(law.exponent.value, -0.5, 1e-12);
  EXPECT_NEAR(law.exponent.error, 0.0, 1e-12);
  EXPECT_NEAR(law.coefficient, 3.0, 1e-12);
  EXPECT_NEAR(law_error(law, 9.0), 1.0, 1e-12);
  EXPECT_NEAR(law_seconds(law, 1.0), 9.0, 1e-11);
}

TEST(ErrorTime, AnotherExponentIsMeasuredNotAssumed) {
  // se = 2/t: the fit reports k = -1; the 1/sqrt(t) coefficient is the geometric mean of se sqrt(t).
  const std::vector<double> t{1, 4, 16};
  const std::vector<double> se{2.0, 0.5, 0.125};
  const ErrorLaw law = fit_error_law(t, se);
  EXPECT_NEAR(law.exponent.value, -1.0, 1e-12);
  EXPECT_NEAR(law.coefficient, 1.0, 1e-12);  // cbrt(2 x 1 x 0.5)
}

TEST(ErrorTime, NoisyPointsGiveAnExponentWithAnHonestError) {
  // 5 % multiplicative scatter about se = 1/sqrt(t): the exponent's error is about the size of its miss.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  int covered = 0;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> t, se;
    for (int i = 0; i < 8; ++i) {
      t.push_back(std::pow(2.0, i));
      se.push_back(std::exp(noise(rng)) / std::sqrt(t.back()));
    }
    const ErrorLaw law = fit_error_law(t, se);
    ASSERT_GT(law.exponent.error, 0.0);
    if (std::abs(law.exponent.value + 0.5) < law.exponent.error) ++covered;
  }
  // A 1-sigma interval of a t-distributed estimate with 6 degrees of freedom covers 64 %.
  EXPECT_GT(covered, trials * 0.54);
  EXPECT_LT(covered, trials * 0.74);
}

TEST(ErrorTime, UnusablePointsAreLeftOutAndTooFewGiveNoExponent) {
  const double nan = std::nan("");
  const ErrorLaw law = fit_error_law({1, 2, 4, 8}, {1.0, nan, 0.0, 1.0 / std::sqrt(8.0)});
  EXPECT_EQ(law.points, 2);
  EXPECT_TRUE(std::isnan(law.exponent.value));
  EXPECT_NEAR(law.coefficient, 1.0, 1e-12);
  EXPECT_EQ(fit_error_law({}, {}).points, 0);
  EXPECT_TRUE(std::isnan(fit_error_law({}, {}).coefficient));
  EXPECT_TRUE(std::isnan(fit_error_law({2, 2, 2}, {1, 1, 1}).exponent.value));  // one time only
  EXPECT_THROW(fit_error_law({1, 2}, {1}), std::invalid_argument);
}

TEST(ErrorTime, ResolvedShiftTakesOverWhereTheLawReachesIt) {
  ErrorLaw law;
  law.coefficient = 0.1;  // se = 0.1 / sqrt(t)
  const auto s = systematic_shift({1.00, 0.003}, {1.05, 0.004}, law);
  EXPECT_NEAR(s.shift.value, 0.05, 1e-12);
  EXPECT_NEAR(s.shift.error, 0.005, 1e-12);
  EXPECT_TRUE(s.resolved);
  EXPECT_NEAR(s.size, 0.05, 1e-12);
  EXPECT_NEAR(s.takeover_seconds, 4.0, 1e-9);  // 0.1 / sqrt(4) = 0.05
}

TEST(ErrorTime, UnresolvedShiftGivesAnUpperBoundAndALaterTakeover) {
  ErrorLaw law;
  law.coefficient = 0.1;
  const auto s = systematic_shift({1.00, 0.003}, {0.995, 0.004}, law);
  EXPECT_FALSE(s.resolved);
  EXPECT_NEAR(s.size, 0.005 + 2 * 0.005, 1e-12);
  EXPECT_NEAR(s.takeover_seconds, std::pow(0.1 / 0.015, 2), 1e-9);
  const auto undefined = systematic_shift({1.0, 0.1}, {std::nan(""), 0.1}, law);
  EXPECT_FALSE(undefined.resolved);
  EXPECT_TRUE(std::isnan(undefined.size));
  EXPECT_TRUE(std::isnan(undefined.takeover_seconds));
}

TEST(ErrorTime, MemberCountsWeighEachErrorByItsOwnUncertainty) {
  // An error from n members is uncertain by 1/sqrt(2 (n - 1)) in log: a wild point from 3 members pulls
  // the weighted fit far less than the unweighted one.
  const std::vector<double> t{1, 2, 4, 8, 16};
  const std::vector<int> n{3, 6, 12, 24, 48};
  std::vector<double> se;
  for (double x : t) se.push_back(1.0 / std::sqrt(x));
  se[0] *= 3.0;
  const ErrorLaw weighted = fit_error_law(t, se, n), plain = fit_error_law(t, se);
  EXPECT_LT(std::abs(weighted.exponent.value + 0.5), std::abs(plain.exponent.value + 0.5));
  EXPECT_EQ(weighted.degrees_of_freedom, 3);
  EXPECT_GT(weighted.chi2, 0.0);
  EXPECT_TRUE(std::isnan(plain.chi2));
  // The fit's own error: sigma of the slope of a straight-line fit with these weights.
  std::vector<double> exact;
  for (double x : t) exact.push_back(1.0 / std::sqrt(x));
  const ErrorLaw clean = fit_error_law(t, exact, n);
  EXPECT_NEAR(clean.exponent.value, -0.5, 1e-12);
  EXPECT_NEAR(clean.chi2, 0.0, 1e-20);
  double sw = 0, swx = 0, swxx = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double w = 2.0 * (n[i] - 1), x = std::log(t[i]);
    sw += w, swx += w * x, swxx += w * x * x;
  }
  EXPECT_NEAR(clean.exponent.error, std::sqrt(sw / (sw * swxx - swx * swx)), 1e-12);
  EXPECT_THROW(fit_error_law({1, 2}, {1, 1}, {1, 4}), std::invalid_argument);
  EXPECT_THROW(fit_error_law({1, 2}, {1, 1}, {4}), std::invalid_argument);
}
