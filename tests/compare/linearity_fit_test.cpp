#include "silofill/compare/linearity_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "silofill/continuum/monodisperse.hpp"

namespace silofill::compare {
namespace {

// R(x) from the closed forms: thin flow R = Q x/(v L), and the conservative velocity correction
// R = Q (x + lambda/gamma)/(v0 L) with lambda/gamma = 2. Q = 0.3, v = 0.9, L = 200, x = 0.5 .. 199.5,
// sigma_R = 0.005 (1.5% of R(L)).
constexpr double kQ = 0.3, kV = 0.9, kL = 200.0, kSigma = 0.005, kEll = 2.0;

struct Profile {
  std::vector<double> x, R, sigma;
};

Profile synthetic(std::mt19937_64& rng, double ell, double sigma) {
  std::normal_distribution<double> noise(0.0, 1.0);
  Profile p;
  for (int b = 0; b < 200; ++b) {
    const double x = b + 0.5;
    p.x.push_back(x);
    p.R.push_back(continuum::conservative_R(x, kQ, kV, kL, ell, 1.0) + sigma * noise(rng));
    p.sigma.push_back(kSigma);
  }
  return p;
}

// Proportional data. 4 sigma for parameters (6e-5 two-sided); chi2/dof of 198 dof has standard deviation
// sqrt(2/198) = 0.10, band 4 of them; the largest |pull| of 200 normals exceeds 4.5 with probability
// 200 * 6.8e-6 = 0.14%.
TEST(LinearityFit, ProportionalDataIsLinearThroughTheOrigin) {
  std::mt19937_64 rng(13);
  const Profile p = synthetic(rng, 0.0, kSigma);
  const LinearityFit fit = fit_linearity(p.x, p.R, p.sigma, 0.0, kL);
  const double b_true = kQ / (kV * kL);
  EXPECT_LT(std::abs(fit.line.parameters(0) - b_true), 4.0 * fit.line.error(0));
  EXPECT_LT(std::abs(fit.intercept_pull()), 4.0);
  EXPECT_LT(std::abs(fit.proportional.parameters(0) - b_true), 4.0 * fit.proportional.error(0));
  EXPECT_NEAR(fit.proportional.chi2_per_dof(), 1.0, 0.4);
  EXPECT_LT(fit.proportional_deviation.max_abs_pull, 4.5);
  EXPECT_EQ(fit.proportional_deviation.pull.size(), 200u);
  std::cout << "[measured] b = " << fit.proportional.parameters(0) << " +- " << fit.proportional.error(0)
            << " (true " << b_true << "), chi2/dof = " << fit.proportional.chi2_per_dof()
            << ", max |pull| = " << fit.proportional_deviation.max_abs_pull << ", intercept pull "
            << fit.intercept_pull() << "\n";
}

// The conservative form's offset: noise-free data are fitted exactly by the line (residuals at round-off,
// c/b = lambda/gamma to 1e-12), while the proportional fit deviates most at the far wall, where the relative
// deviation (R - b x)/(b x) ~ ell/x is largest.
TEST(LinearityFit, OffsetOfTheConservativeFormIsDetected) {
  std::mt19937_64 rng(14);
  const Profile exact = synthetic(rng, kEll, 0.0);
  const LinearityFit e = fit_linearity(exact.x, exact.R, exact.sigma, 0.0, kL);
  EXPECT_NEAR(e.offset.value, kEll, 1e-12);
  EXPECT_LT(e.line_deviation.max_abs_pull, 1e-10);
  EXPECT_DOUBLE_EQ(e.proportional_deviation.max_abs_pull_x, 0.5);
  EXPECT_GT(e.proportional_deviation.relative[0], 1.0);  // ~ ell/x = 4 at x = 0.5, less the slope shift

  // With ell = 5 the offset's expected significance is ell/sigma_ell = 5/0.43 = 11.6 (sigma_ell = sigma_c/b
  // for this grid and noise), so "> 4 sigma" fails only for a 7.6-sigma fluctuation.
  const double ell = 5.0;
  const Profile noisy = synthetic(rng, ell, kSigma);
  const LinearityFit n = fit_linearity(noisy.x, noisy.R, noisy.sigma, 0.0, kL);
  EXPECT_LT(std::abs(n.offset.value - ell), 4.0 * n.offset.error);
  EXPECT_GT(n.intercept_pull(), 4.0);
  std::cout << "[measured] offset c/b = " << n.offset.value << " +- " << n.offset.error << " (true " << ell
            << "), intercept pull " << n.intercept_pull() << ", proportional chi2/dof "
            << n.proportional.chi2_per_dof() << "\n";
}

// N = 1000 realisations: pull std of b, c (line) and b (proportional) within 10% of 1 (4.5 standard errors
// of a sample std), mean within 0.13 (4/sqrt(N)).
TEST(LinearityFit, PullsHaveUnitWidth) {
  std::mt19937_64 rng(15);
  const int N = 1000;
  const double b_true = kQ / (kV * kL), c_true = b_true * kEll;
  double s[3] = {}, s2[3] = {};
  for (int t = 0; t < N; ++t) {
    const Profile p = synthetic(rng, kEll, kSigma);
    const LinearityFit fit = fit_linearity(p.x, p.R, p.sigma, 0.0, kL);
    const Profile q = synthetic(rng, 0.0, kSigma);
    const LinearityFit prop = fit_linearity(q.x, q.R, q.sigma, 0.0, kL);
    const double pulls[3] = {(fit.line.parameters(0) - b_true) / fit.line.error(0),
                             (fit.line.parameters(1) - c_true) / fit.line.error(1),
                             (prop.proportional.parameters(0) - b_true) / prop.proportional.error(0)};
    for (int j = 0; j < 3; ++j) {
      s[j] += pulls[j];
      s2[j] += pulls[j] * pulls[j];
    }
  }
  for (int j = 0; j < 3; ++j) {
    const double mean = s[j] / N, sd = std::sqrt(s2[j] / N - mean * mean);
    EXPECT_NEAR(mean, 0.0, 0.13) << j;
    EXPECT_NEAR(sd, 1.0, 0.10) << j;
    std::cout << "[measured] pull " << j << ": mean " << mean << " sd " << sd << "\n";
  }
}

TEST(LinearityFit, BadInputThrows) {
  std::mt19937_64 rng(1);
  Profile p = synthetic(rng, 0.0, kSigma);
  EXPECT_THROW(fit_linearity(p.x, p.R, p.sigma, 10.0, 10.9), std::invalid_argument);
  p.R[20] = std::nan("");
  EXPECT_THROW(fit_linearity(p.x, p.R, p.sigma, 0.0, kL), std::invalid_argument);
  EXPECT_NO_THROW(fit_linearity(p.x, p.R, p.sigma, 30.0, kL));
}

}  // namespace
}  // namespace silofill::compare
