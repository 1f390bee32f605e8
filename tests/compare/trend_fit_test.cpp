#include "silofill/compare/trend_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace silofill::compare {
namespace {

const std::vector<double> kX{0.05, 0.15, 0.35, 0.5};

TEST(TrendFit, ExactLawsAreRecoveredAndChosen) {
  const std::vector<double> s(4, 0.01);
  std::vector<double> prop, line, flat;
  for (double x : kX) {
    prop.push_back(1.2 * x);
    line.push_back(0.15 + 0.9 * x);
    flat.push_back(0.59);
  }
  const TrendFits p = fit_trend(kX, prop, s);
  EXPECT_NEAR(p.proportional.parameters(0), 1.2, 1e-12);
  EXPECT_NEAR(p.proportional.chi2, 0.0, 1e-18);
  EXPECT_NEAR(p.line.parameters(0), 0.0, 1e-12);
  EXPECT_EQ(p.table.best_name(), "proportional");  // one parameter fewer than the line, same chi2
  EXPECT_NEAR(p.proportional.p_value(), 1.0, 1e-12);

  const TrendFits l = fit_trend(kX, line, s);
  EXPECT_NEAR(l.line.parameters(0), 0.15, 1e-12);
  EXPECT_NEAR(l.line.parameters(1), 0.9, 1e-12);
  EXPECT_EQ(l.table.best_name(), "line");
  EXPECT_LT(l.proportional.p_value(), 1e-6);

  const TrendFits c = fit_trend(kX, flat, s);
  EXPECT_NEAR(c.constant.parameters(0), 0.59, 1e-12);
  EXPECT_EQ(c.table.best_name(), "constant");
  EXPECT_EQ(c.points, 4);
}

TEST(TrendFit, APowerLawIsRecoveredAndNeedsPositiveValues) {
  const std::vector<double> s(4, 0.01);
  std::vector<double> y;
  for (double x : kX) y.push_back(0.84 * std::pow(x, 0.53));
  const TrendFits t = fit_trend(kX, y, s);
  ASSERT_TRUE(t.power_fitted);
  EXPECT_NEAR(t.power.parameters(0), 0.84, 1e-8);
  EXPECT_NEAR(t.power.parameters(1), 0.53, 1e-8);
  EXPECT_EQ(t.table.best_name(), "power law");
  EXPECT_GT(t.table.rows[2].delta_aic, 10.0);  // the line misses the curvature at 0.01 errors
  // x = 0 has no power law: listed, never chosen.
  const TrendFits z = fit_trend({0.0, 0.1, 0.2, 0.3}, {0.0, 0.1, 0.2, 0.3}, s);
  EXPECT_FALSE(z.power_fitted);
  EXPECT_FALSE(z.table.rows[3].valid);
  EXPECT_EQ(z.table.best_name(), "proportional");
}

// The fits' errors are the true ones: over many noisy trials the line's slope scatters by its error.
TEST(TrendFit, SlopeErrorMatchesTheScatter) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::vector<double> s{0.006, 0.009, 0.010, 0.011};
  const int trials = 3000;
  double sum = 0, sum2 = 0, err = 0;
  for (int n = 0; n < trials; ++n) {
    std::vector<double> y;
    for (std::size_t i = 0; i < kX.size(); ++i) y.push_back(0.15 + 0.9 * kX[i] + s[i] * g(rng));
    const TrendFits t = fit_trend(kX, y, s);
    sum += t.line.parameters(1);
    sum2 += t.line.parameters(1) * t.line.parameters(1);
    err = t.line.error(1);  // the same every trial: it depends on x and sigma only
  }
  const double mean = sum / trials, sd = std::sqrt(sum2 / trials - mean * mean);
  EXPECT_NEAR(mean, 0.9, 4 * sd / std::sqrt(trials));
  EXPECT_NEAR(sd / err, 1.0, 4 / std::sqrt(2.0 * trials));
}

TEST(TrendFit, UnusablePointsAreLeftOutAndTooFewThrow) {
  const std::vector<double> x{0.1, 0.2, NAN, 0.4, 0.5}, y{0.1, 0.2, 0.3, NAN, 0.5},
      s{0.01, 0.01, 0.01, 0.01, 0.0};
  EXPECT_THROW(fit_trend(x, y, s), std::invalid_argument);  // 2 usable points
  const std::vector<double> s2{0.01, 0.01, 0.01, 0.01, 0.01};
  EXPECT_EQ(fit_trend(x, y, s2).points, 3);
  EXPECT_THROW(fit_trend({0.1, 0.2}, {0.1}, {0.01}), std::invalid_argument);
}

}  // namespace
}  // namespace silofill::compare
