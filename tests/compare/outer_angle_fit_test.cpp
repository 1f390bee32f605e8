#include "silofill/compare/outer_angle_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "silofill/continuum/monodisperse.hpp"

namespace silofill::compare {
namespace {

// Synthetic outer-region profile from the closed form theta = theta_rep - v/(gamma x) (continuum), theta_rep
// = 57 deg, v = 0.9, gamma = 0.09 (c = v/gamma = 10), x = 0.5 .. 199.5 (L = 200 columns), sigma = 0.01 rad.
constexpr double kThetaRep = 57.0 * M_PI / 180.0, kV = 0.9, kGamma = 0.09, kSigma = 0.01;

struct Profile {
  std::vector<double> x, theta, sigma;
};

Profile synthetic(std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, kSigma);
  Profile p;
  for (int b = 0; b < 200; ++b) {
    p.x.push_back(b + 0.5);
    p.theta.push_back(continuum::thin_flow_theta(b + 0.5, kThetaRep, kV, kGamma) + noise(rng));
    p.sigma.push_back(kSigma);
  }
  return p;
}

// 4 sigma: two-sided Gaussian probability 6e-5 per parameter (fixed seed: deterministic).
TEST(OuterAngleFit, RecoversThetaRepAndC) {
  std::mt19937_64 rng(41);
  const Profile p = synthetic(rng);
  const OuterAngleFit fit = fit_outer_angle(p.x, p.theta, p.sigma, 20.0, 180.0);
  EXPECT_LT(std::abs(fit.theta_rep.value - kThetaRep), 4.0 * fit.theta_rep.error);
  EXPECT_LT(std::abs(fit.c.value - kV / kGamma), 4.0 * fit.c.error);
  EXPECT_EQ(fit.fit.points, 160);  // x = 20.5 .. 179.5
  EXPECT_EQ(fit.fit.names[0], "theta_rep");
  EXPECT_DOUBLE_EQ(fit.covariance_theta_c, fit.fit.covariance(0, 1));
  std::cout << "[measured] theta_rep = " << fit.theta_rep.value << " +- " << fit.theta_rep.error << " (true "
            << kThetaRep << "), c = " << fit.c.value << " +- " << fit.c.error
            << ", chi2/dof = " << fit.chi2_per_dof() << "\n";
}

// Errors right: N = 1000 realisations; pull std within 10% of 1 (its standard error 1/sqrt(2(N-1)) = 0.022:
// 4.5 of them), pull mean within 0.13 (4/sqrt(N)). gamma = v/c with v ~ N(0.9, 0.01) independent: its pull
// too (first-order propagation; the neglected second order is (sigma_c/c)^2 ~ 1e-4 relative).
TEST(OuterAngleFit, PullsOfThetaRepCAndGammaHaveUnitWidth) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> v_noise(0.0, 0.01);
  const int N = 1000;
  double s[3] = {}, s2[3] = {};
  for (int t = 0; t < N; ++t) {
    const Profile p = synthetic(rng);
    const OuterAngleFit fit = fit_outer_angle(p.x, p.theta, p.sigma, 20.0, 180.0);
    const Measurement g = gamma_from_outer_fit(fit, {kV + v_noise(rng), 0.01});
    const double pulls[3] = {(fit.theta_rep.value - kThetaRep) / fit.theta_rep.error,
                             (fit.c.value - kV / kGamma) / fit.c.error, (g.value - kGamma) / g.error};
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

TEST(OuterAngleFit, GammaErrorPropagation) {
  OuterAngleFit fit;
  fit.c = {10.0, 0.5};
  const Measurement g = gamma_from_outer_fit(fit, {0.9, 0.018});
  EXPECT_DOUBLE_EQ(g.value, 0.09);
  // relative errors 5% (c) and 2% (v) in quadrature
  EXPECT_NEAR(g.error, 0.09 * std::hypot(0.05, 0.02), 1e-15);
  fit.c = {0.0, 0.1};
  EXPECT_THROW(gamma_from_outer_fit(fit, {0.9, 0.01}), std::invalid_argument);
}

// The outer region: on the law itself (independent noise, so every point may be tested: stride 1) the
// first start passes; with a steep extra deficit below x = 130 the region starts above it (within the few
// points a small deficit hides in the noise); with a profile the law fits nowhere, found = false and the
// largest-p start is named.
TEST(OuterAngleFit, OuterRegionStartsWhereTheLawHolds) {
  std::mt19937_64 rng(43);
  Profile p = synthetic(rng);
  OuterRegionCriterion c;
  c.stride = 1;
  const OuterRegion all = outer_region(p.x, p.theta, p.sigma, 100.0, 180.0, c);
  EXPECT_TRUE(all.found) << all.reason;
  EXPECT_DOUBLE_EQ(all.x_lo, 100.5);
  EXPECT_DOUBLE_EQ(all.x_hi, 179.5);
  for (std::size_t i = 0; i < p.x.size(); ++i)
    if (p.x[i] < 130.0) p.theta[i] -= 0.4 * (130.0 - p.x[i]) / 30.0;
  const OuterRegion cut = outer_region(p.x, p.theta, p.sigma, 100.0, 180.0, c);
  EXPECT_TRUE(cut.found) << cut.reason;
  EXPECT_GE(cut.x_lo, 126.0);
  EXPECT_LE(cut.x_lo, 130.5);
  for (std::size_t i = 0; i < p.x.size(); ++i) p.theta[i] += (i % 2 ? 0.05 : -0.05);  // 5 sigma zigzag
  const OuterRegion none = outer_region(p.x, p.theta, p.sigma, 100.0, 180.0, c);
  EXPECT_FALSE(none.found);
  EXPECT_NE(none.reason.find("fits no region"), std::string::npos) << none.reason;
  EXPECT_GE(none.x_lo, 100.5);
  OuterRegionCriterion bad;
  bad.min_independent = 2;
  EXPECT_THROW(outer_region(p.x, p.theta, p.sigma, 100.0, 180.0, bad), std::invalid_argument);
  EXPECT_THROW(outer_region(p.x, p.theta, p.sigma, 100.0, 102.0, c), std::invalid_argument);  // 2 points
  std::cout << "[measured] outer region with the deficit: [" << cut.x_lo << ", " << cut.x_hi << "], "
            << cut.reason << "\n";
}

TEST(OuterAngleFit, BadInputThrows) {
  std::mt19937_64 rng(1);
  Profile p = synthetic(rng);
  EXPECT_THROW(fit_outer_angle(p.x, p.theta, p.sigma, 20.0, 20.9), std::invalid_argument);  // one point
  EXPECT_THROW(fit_outer_angle(p.x, p.theta, p.sigma, 30.0, 20.0), std::invalid_argument);  // empty window
  Profile bad = p;
  bad.sigma[50] = 0.0;
  try {
    fit_outer_angle(bad.x, bad.theta, bad.sigma, 20.0, 180.0);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sigma[50]"), std::string::npos) << e.what();
  }
  bad = p;
  bad.theta[60] = std::nan("");
  EXPECT_THROW(fit_outer_angle(bad.x, bad.theta, bad.sigma, 20.0, 180.0), std::invalid_argument);
  bad.theta[60] = 0.0;
  bad.theta[5] = std::nan("");  // outside the window: ignored
  EXPECT_NO_THROW(fit_outer_angle(bad.x, bad.theta, bad.sigma, 20.0, 180.0));
  bad.x.pop_back();
  EXPECT_THROW(fit_outer_angle(bad.x, bad.theta, bad.sigma, 20.0, 180.0), std::invalid_argument);
}

}  // namespace
}  // namespace silofill::compare
