#include "silofill/compare/linear_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace silofill::compare {
namespace {

TEST(LinearFit, ExactLineIsRecovered) {
  std::vector<double> x, y;
  for (int i = 1; i <= 20; ++i) {
    x.push_back(i);
    y.push_back(2.5 - 0.75 * i);
  }
  const LinearFit fit = fit_line(x, y);
  EXPECT_NEAR(fit.parameters(0), 2.5, 1e-13);
  EXPECT_NEAR(fit.parameters(1), -0.75, 1e-14);
  EXPECT_NEAR(fit.chi2, 0.0, 1e-20);
  EXPECT_EQ(fit.degrees_of_freedom, 18);
}

// Weighted line fit: the covariance must equal the textbook closed form (Numerical Recipes 15.2).
TEST(LinearFit, WeightedCovarianceMatchesClosedForm) {
  std::vector<double> x, y, s;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    x.push_back(0.3 * i);
    s.push_back(0.1 + 0.01 * i);
    y.push_back(1.0 + 2.0 * x.back() + s.back() * noise(rng));
  }
  const LinearFit fit = fit_line(x, y, s);
  double S = 0, Sx = 0, Sxx = 0;
  for (int i = 0; i < 50; ++i) {
    const double w = 1 / (s[i] * s[i]);
    S += w;
    Sx += w * x[i];
    Sxx += w * x[i] * x[i];
  }
  const double delta = S * Sxx - Sx * Sx;
  EXPECT_NEAR(fit.covariance(0, 0), Sxx / delta, 1e-12 * Sxx / delta);
  EXPECT_NEAR(fit.covariance(1, 1), S / delta, 1e-12 * S / delta);
  EXPECT_NEAR(fit.covariance(0, 1), -Sx / delta, 1e-12 * Sx / delta);
  EXPECT_NEAR(fit.parameters(1), 2.0, 5 * fit.error(1));
}

// With unit weights, the covariance is scaled by chi2/dof: the quoted errors must cover the truth at the
// rate the normal distribution says (checked over many synthetic data sets).
TEST(LinearFit, UnweightedErrorsHaveCorrectCoverage) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.2);
  int covered = 0;
  const int trials = 2000;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> x, y;
    for (int i = 1; i <= 30; ++i) {
      x.push_back(i);
      y.push_back(0.04 * i + noise(rng));
    }
    const LinearFit fit = fit_proportional(x, y);
    covered += std::abs(fit.parameters(0) - 0.04) < fit.error(0);
  }
  EXPECT_NEAR(static_cast<double>(covered) / trials, 0.683, 0.03);
}

TEST(LinearFit, RejectsBadInput) {
  EXPECT_THROW(fit_line({1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(fit_line({1.0, 2.0, 3.0}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(fit_line({1.0, 1.0, 1.0}, {1.0, 2.0, 3.0}), std::invalid_argument);  // rank deficient
  EXPECT_THROW(fit_line({1.0, 2.0, 3.0}, {1.0, 2.0, 3.0}, {1.0, 0.0, 1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace silofill::compare
