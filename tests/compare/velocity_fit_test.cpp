#include "silofill/compare/velocity_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

namespace silofill::compare {
namespace {

// The paper's velocity profile v = v0 - a/x with v0 = 0.90, a = 1.6 at x = 4.5 .. 199.5, sigma_v = 0.02.
constexpr double kV0 = 0.9, kA = 1.6, kSigma = 0.02;

struct Profile {
  std::vector<double> x, v, sigma;
};

Profile synthetic(std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, kSigma);
  Profile p;
  for (int b = 4; b < 200; ++b) {
    p.x.push_back(b + 0.5);
    p.v.push_back(kV0 - kA / (b + 0.5) + noise(rng));
    p.sigma.push_back(kSigma);
  }
  return p;
}

// 4 sigma: two-sided Gaussian probability 6e-5 per parameter.
TEST(VelocityFit, RecoversV0AndA) {
  std::mt19937_64 rng(7);
  const Profile p = synthetic(rng);
  const VelocityFit fit = fit_velocity(p.x, p.v, p.sigma, 0.0, 200.0);
  EXPECT_LT(std::abs(fit.v0.value - kV0), 4.0 * fit.v0.error);
  EXPECT_LT(std::abs(fit.a.value - kA), 4.0 * fit.a.error);
  std::cout << "[measured] v0 = " << fit.v0.value << " +- " << fit.v0.error << ", a = " << fit.a.value
            << " +- " << fit.a.error << ", chi2/dof = " << fit.chi2_per_dof() << "\n";
}

// N = 1000 realisations: pull std within 10% of 1 (4.5 standard errors of a sample std), mean within 0.13
// (4/sqrt(N)). lambda = a gamma/v0 with gamma ~ N(0.09, 0.003): its pull too (first order; the neglected
// second-order terms are ~(sigma/value)^2 < 1e-2 relative).
TEST(VelocityFit, PullsOfV0ALambdaHaveUnitWidth) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> g_noise(0.0, 0.003);
  const double gamma = 0.09, lambda = kA * gamma / kV0;
  const int N = 1000;
  double s[3] = {}, s2[3] = {};
  for (int t = 0; t < N; ++t) {
    const Profile p = synthetic(rng);
    const VelocityFit fit = fit_velocity(p.x, p.v, p.sigma, 0.0, 200.0);
    const Measurement l = lambda_from_velocity(fit, {gamma + g_noise(rng), 0.003});
    const double pulls[3] = {(fit.v0.value - kV0) / fit.v0.error, (fit.a.value - kA) / fit.a.error,
                             (l.value - lambda) / l.error};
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

TEST(VelocityFit, BadInputThrows) {
  std::mt19937_64 rng(1);
  Profile p = synthetic(rng);
  p.x[3] = -1.0;
  EXPECT_THROW(fit_velocity(p.x, p.v, p.sigma, -5.0, 200.0), std::invalid_argument);  // x <= 0 in the window
  EXPECT_NO_THROW(fit_velocity(p.x, p.v, p.sigma, 1.0, 200.0));
  p.sigma[10] = -0.1;
  EXPECT_THROW(fit_velocity(p.x, p.v, p.sigma, 1.0, 200.0), std::invalid_argument);
}

}  // namespace
}  // namespace silofill::compare
