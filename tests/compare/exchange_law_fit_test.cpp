#include "silofill/compare/exchange_law_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "silofill/compare/outer_angle_fit.hpp"

namespace silofill::compare {
namespace {

// A pile that obeys the local law theta = theta_rep - K/R with a rolling layer that is not proportional to
// x: R = b (x + x0), the lattice's R near the far wall. L = 200, u = Q/L = 0.3/200, gamma = 0.09.
constexpr double kThetaRep = 50.0 * M_PI / 180.0, kU = 0.3 / 200.0, kGamma = 0.09, kB = 0.004, kX0 = 8.0;
constexpr double kSigmaTheta = 0.01, kSigmaR = 0.005;
constexpr int kStride = 5;

struct Profile {
  std::vector<double> x, theta, sigma_theta, R, sigma_R;
};

Profile synthetic(std::mt19937_64* rng) {
  std::normal_distribution<double> noise(0.0, 1.0);
  Profile p;
  for (int b = 0; b < 200; ++b) {
    const double x = b + 0.5, R = kB * (x + kX0);
    const double dtheta = rng ? kSigmaTheta * noise(*rng) : 0.0, dR = rng ? kSigmaR * noise(*rng) : 0.0;
    p.x.push_back(x);
    p.theta.push_back(kThetaRep - kU / (kGamma * R) + dtheta);
    p.sigma_theta.push_back(kSigmaTheta);
    p.R.push_back(R + dR);
    p.sigma_R.push_back(kSigmaR);
  }
  return p;
}

TEST(ExchangeLawFit, RecoversThetaRepAndGammaExactlyFromExactData) {
  const Profile p = synthetic(nullptr);
  const ExchangeLawFit f =
      fit_exchange_law(p.x, p.theta, p.sigma_theta, p.R, p.sigma_R, kU, 20.0, 180.0, kStride);
  EXPECT_NEAR(f.theta_rep.value, kThetaRep, 1e-12);
  EXPECT_NEAR(f.gamma.value, kGamma, 1e-10);
  EXPECT_NEAR(f.K.value, kU / kGamma, 1e-12);
  EXPECT_EQ(f.fit.points, 32);  // x = 20.5, 25.5, ..., 175.5
  EXPECT_LT(f.fit.chi2, 1e-12);
}

// Why the law and not theta_rep - c/x: with R not proportional to x the c/x form misses theta_rep by far more
// than its error on the same exact data, while the law is exact.
TEST(ExchangeLawFit, TheInverseXFormIsBiasedWhereRIsNotProportionalToX) {
  const Profile p = synthetic(nullptr);
  const OuterAngleFit c_over_x = fit_outer_angle(p.x, p.theta, p.sigma_theta, 20.0, 180.0);
  EXPECT_GT(std::abs(c_over_x.theta_rep.value - kThetaRep), 5.0 * c_over_x.theta_rep.error);
  std::cout << "[measured] theta_rep - c/x gives " << c_over_x.theta_rep.value * 180 / M_PI << " deg (true "
            << kThetaRep * 180 / M_PI << ", error " << c_over_x.theta_rep.error * 180 / M_PI << ")\n";
}

// Errors right, the error of R included: N = 1000 noisy profiles; the pulls of theta_rep and gamma have a
// mean within 0.13 (4/sqrt(N)) of 0 and a width within 10% of 1 (4.5 standard errors of a width). The
// effective variance is first order in sigma_R/R (at most 0.05 here), so the small bias it leaves is well
// inside these bounds.
TEST(ExchangeLawFit, PullsOfThetaRepAndGammaHaveUnitWidth) {
  std::mt19937_64 rng(7);
  const int N = 1000;
  double s[2] = {}, s2[2] = {};
  for (int t = 0; t < N; ++t) {
    const Profile p = synthetic(&rng);
    const ExchangeLawFit f =
        fit_exchange_law(p.x, p.theta, p.sigma_theta, p.R, p.sigma_R, kU, 20.0, 180.0, kStride);
    const double pulls[2] = {(f.theta_rep.value - kThetaRep) / f.theta_rep.error,
                             (f.gamma.value - kGamma) / f.gamma.error};
    for (int k = 0; k < 2; ++k) {
      s[k] += pulls[k];
      s2[k] += pulls[k] * pulls[k];
    }
  }
  for (int k = 0; k < 2; ++k) {
    const double mean = s[k] / N, width = std::sqrt(s2[k] / N - mean * mean);
    EXPECT_LT(std::abs(mean), 0.13) << "parameter " << k;
    EXPECT_NEAR(width, 1.0, 0.1) << "parameter " << k;
    std::cout << "[measured] pull " << k << ": mean " << mean << ", width " << width << "\n";
  }
}

TEST(ExchangeLawFit, RefusesAColumnWithoutRollingGrains) {
  Profile p = synthetic(nullptr);
  p.R[100] = 0.0;  // x = 100.5, a thinned point of [20, 180]
  try {
    (void)fit_exchange_law(p.x, p.theta, p.sigma_theta, p.R, p.sigma_R, kU, 20.0, 180.0, kStride);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("R[100] = 0 at x = 100.5"), std::string::npos) << e.what();
  }
}

TEST(ExchangeLawFit, RefusesBadArguments) {
  const Profile p = synthetic(nullptr);
  auto fit = [&](double u, double lo, double hi, int stride) {
    return fit_exchange_law(p.x, p.theta, p.sigma_theta, p.R, p.sigma_R, u, lo, hi, stride);
  };
  EXPECT_THROW(fit(0.0, 20.0, 180.0, kStride), std::invalid_argument);
  EXPECT_THROW(fit(kU, 20.0, 180.0, 0), std::invalid_argument);
  EXPECT_THROW(fit(kU, 20.0, 30.0, kStride), std::invalid_argument);  // 2 independent points
  std::vector<double> shorter(p.R.begin(), p.R.end() - 1);
  EXPECT_THROW(fit_exchange_law(p.x, p.theta, p.sigma_theta, shorter, p.sigma_R, kU, 20.0, 180.0, kStride),
               std::invalid_argument);
}

}  // namespace
}  // namespace silofill::compare
