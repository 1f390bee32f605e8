#include "silofill/compare/rt_transform_fit.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

#include "silofill/continuum/rt_equation.hpp"

namespace silofill::compare {
namespace {

using continuum::RtForm;

// Synthetic R(x) from the library's R_t solver: Q = 0.3, L = 200, v0 = 0.9, gamma = 0.09 and the paper's
// lambda = 0.1 (ell = lambda/gamma = 1.11, kappa = 5.6e-3). The minus form then has its turning point at
// x* = L kappa (1 - ln kappa) = 6.88, so every window starts at x = 7.5 (columns 7..199).
constexpr double kQ = 0.3, kL = 200.0, kV0 = 0.9, kGamma = 0.09, kLambda = 0.1;

struct Profile {
  std::vector<double> x, R, sigma;
};

Profile synthetic(RtForm form, double lambda, double sigma, double noise, std::mt19937_64& rng,
                  double x_first = 7.5) {
  continuum::RtProblem pb;
  pb.Q = kQ;
  pb.L = kL;
  pb.v0 = kV0;
  pb.lambda = lambda;
  pb.gamma = kGamma;
  pb.form = form;
  std::normal_distribution<double> gauss(0.0, 1.0);
  Profile p;
  for (int b = 0; b < 200; ++b) {
    const double x = b + 0.5;
    if (x < x_first) continue;
    const continuum::Root r = continuum::solve_rt(pb, x);
    EXPECT_EQ(r.status, continuum::RootStatus::ok) << x;
    p.x.push_back(x);
    p.R.push_back(r.value + noise * gauss(rng));
    p.sigma.push_back(sigma);
  }
  return p;
}

RtFitSetup setup(LambdaSign sign = LambdaSign::non_negative) {
  RtFitSetup s;
  s.Q = kQ;
  s.L = kL;
  s.gamma = {kGamma, 0.0};
  s.sign = sign;
  return s;
}

// Each form fitted to its own data (sigma = 0.002, ~0.6% of R(L)): lambda and v0 within 4 standard errors
// (two-sided Gaussian probability 6e-5 each; fixed seed).
TEST(RtTransformFit, RecoversLambdaForEachForm) {
  std::mt19937_64 rng(21);
  for (const RtForm form : {RtForm::paper, RtForm::minus, RtForm::conservative}) {
    const Profile p = synthetic(form, kLambda, 0.002, 0.002, rng);
    const RtFormFit fit = fit_rt_form(form, p.x, p.R, p.sigma, setup());
    ASSERT_EQ(fit.status, RtFitStatus::ok) << fit.message;
    EXPECT_LT(std::abs(fit.lambda.value - kLambda), 4.0 * fit.lambda.error) << fit.message;
    EXPECT_LT(std::abs(fit.v0.value - kV0), 4.0 * fit.v0.error) << fit.message;
    EXPECT_EQ(fit.k, 2);
    EXPECT_EQ(fit.points, 193);
    EXPECT_DOUBLE_EQ(fit.aic, fit.chi2 + 4.0);
    std::cout << "[measured] " << continuum::to_string(form) << ": lambda = " << fit.lambda.value << " +- "
              << fit.lambda.error << ", v0 = " << fit.v0.value << " +- " << fit.v0.error
              << ", chi2/dof = " << fit.chi2 / fit.dof << ", x* = " << fit.turning_point_x << "\n";
  }
}

// The reported errors are right: per form, N = 1000 noise realisations; the pulls of ell and v0 have
// standard deviation within 10% of 1 (the sample std's standard error is 1/sqrt(2(N-1)) = 0.022: 4.5 of
// them) and mean within 0.13 (4/sqrt(N)). Noise sigma = 0.002 makes the model's nonlinearity across +-1
// sigma_ell small (sigma_ell/ell ~ 8%), so the first-order errors should hold. The window starts at x = 15:
// from 7.5 the minus form's turning point (x* = 6.88, moving by |dx*/d ell| sigma_ell = 5.2 x 0.06 = 0.33
// per standard error) lies only ~2 standard errors below the window, some realisations end pressed against
// it (no_solution) and the errors there are not Gaussian (RecoversLambdaForEachForm keeps the 7.5 window).
TEST(RtTransformFit, PullsHaveUnitWidth) {
  std::mt19937_64 rng(22);
  const int N = 1000;
  const auto t0 = std::chrono::steady_clock::now();
  for (const RtForm form : {RtForm::paper, RtForm::minus, RtForm::conservative}) {
    double s[2] = {}, s2[2] = {};
    for (int t = 0; t < N; ++t) {
      const Profile p = synthetic(form, kLambda, 0.002, 0.002, rng, 15.0);
      const RtFormFit fit = fit_rt_form(form, p.x, p.R, p.sigma, setup(LambdaSign::free));
      ASSERT_EQ(fit.status, RtFitStatus::ok) << fit.message;
      const double pulls[2] = {(fit.ell.value - kLambda / kGamma) / fit.ell.error,
                               (fit.v0.value - kV0) / fit.v0.error};
      for (int j = 0; j < 2; ++j) {
        s[j] += pulls[j];
        s2[j] += pulls[j] * pulls[j];
      }
    }
    for (int j = 0; j < 2; ++j) {
      const double mean = s[j] / N, sd = std::sqrt(s2[j] / N - mean * mean);
      EXPECT_NEAR(mean, 0.0, 0.13) << continuum::to_string(form) << " " << j;
      EXPECT_NEAR(sd, 1.0, 0.10) << continuum::to_string(form) << " " << j;
      std::cout << "[measured] " << continuum::to_string(form) << (j == 0 ? " ell" : " v0") << " pull: mean "
                << mean << " sd " << sd << "\n";
    }
  }
  std::cout << "[measured] " << 3 * N << " fits in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
}

// The paper's Fig. 3a inset: on noise-free data the transform R_t(x) is Q x/(v0 L). With the true
// parameters this holds to the solver's accuracy (relative 1e-13 in R, times |1 +- A/R| <= 1.1); with the
// fitted ones to the fit's convergence (xtol = 1e-10 relative in ell and v0, which moves R_t by < 1e-9 R(L)).
TEST(RtTransformFit, TransformIsProportionalToX) {
  std::mt19937_64 rng(23);
  for (const RtForm form : {RtForm::paper, RtForm::minus, RtForm::conservative}) {
    const Profile p = synthetic(form, kLambda, 1e-4, 0.0, rng);
    for (std::size_t i = 0; i < p.x.size(); ++i)
      EXPECT_NEAR(rt_transform(form, p.R[i], kQ, kL, kV0, kLambda / kGamma), kQ * p.x[i] / (kV0 * kL),
                  2e-13 * kQ / kV0);
    const RtFormFit fit = fit_rt_form(form, p.x, p.R, p.sigma, setup());
    ASSERT_EQ(fit.status, RtFitStatus::ok) << fit.message;
    ASSERT_EQ(fit.R_t.size(), p.x.size());
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      EXPECT_NEAR(fit.R_t[i], fit.R_t_line[i], 1e-9 * kQ / kV0);
      EXPECT_NEAR(fit.R_model[i], p.R[i], 1e-9 * kQ / kV0);
    }
    EXPECT_NEAR(fit.lambda.value, kLambda, 1e-8);
  }
}

// The turning point: data whose R(x) falls to zero at x = 5 (the conservative form with lambda/gamma = -5)
// on a window from x = 6.5. The minus form (lambda > 0) bends R down toward the far wall but cannot follow
// below its turning point; its best fit parks the first point at x*: reported as no_solution, no throw.
TEST(RtTransformFit, FitPressedAgainstTheTurningPointReportsNoSolution) {
  Profile p;
  for (int b = 6; b < 200; ++b) {
    p.x.push_back(b + 0.5);
    p.R.push_back(kQ * (b + 0.5 - 5.0) / (kV0 * kL));
    p.sigma.push_back(0.001);
  }
  RtFormFit fit;
  ASSERT_NO_THROW(fit = fit_rt_form(RtForm::minus, p.x, p.R, p.sigma, setup()));
  EXPECT_EQ(fit.status, RtFitStatus::no_solution) << fit.message;
  EXPECT_FALSE(fit.usable());
  EXPECT_GT(fit.fit.rejected_outside_domain, 0);
  EXPECT_GT(fit.turning_point_x, 6.0);
  EXPECT_LE(fit.turning_point_x, 6.5);
  EXPECT_NE(fit.message.find("turning point"), std::string::npos) << fit.message;
  // The model itself reports no_solution below x*, never a number.
  const std::vector<continuum::Root> below =
      rt_model_profile(RtForm::minus, {1.0, 3.0, 6.0, 10.0}, kQ, kL, fit.v0.value, fit.ell.value);
  EXPECT_EQ(below[0].status, continuum::RootStatus::no_solution);
  EXPECT_TRUE(std::isnan(below[0].value));
  EXPECT_EQ(below[3].status, continuum::RootStatus::ok);
  // The conservative form describes the same data exactly (lambda/gamma = -5) when the sign is free.
  const RtFormFit cons = fit_rt_form(RtForm::conservative, p.x, p.R, p.sigma, setup(LambdaSign::free));
  EXPECT_EQ(cons.status, RtFitStatus::ok) << cons.message;
  EXPECT_NEAR(cons.ell.value, -5.0, 1e-8);
}

// R(x) cannot tell the paper form with lambda from the minus form with -lambda (the same equation): with a
// free sign both fit equally (chi2 equal to the fit's convergence, 1e-8 relative here), lambda mirrored;
// restricted to lambda >= 0 the minus form fitted to paper data sits at the bound lambda = 0.
TEST(RtTransformFit, SignOfLambdaSeparatesPaperAndMinus) {
  std::mt19937_64 rng(24);
  const Profile p = synthetic(RtForm::paper, kLambda, 0.002, 0.002, rng);
  const RtFormFit paper = fit_rt_form(RtForm::paper, p.x, p.R, p.sigma, setup(LambdaSign::free));
  const RtFormFit minus_free = fit_rt_form(RtForm::minus, p.x, p.R, p.sigma, setup(LambdaSign::free));
  EXPECT_NEAR(minus_free.lambda.value, -paper.lambda.value, 1e-6 * paper.lambda.error);
  EXPECT_NEAR(minus_free.chi2, paper.chi2, 1e-8 * paper.chi2);
  const RtFormFit minus = fit_rt_form(RtForm::minus, p.x, p.R, p.sigma, setup());
  EXPECT_EQ(minus.status, RtFitStatus::at_lambda_bound) << minus.message;
  EXPECT_EQ(minus.lambda.value, 0.0);
  EXPECT_TRUE(std::isnan(minus.lambda.error));
  EXPECT_EQ(minus.k, 2);  // the bounded parameter still counts in the AIC
  EXPECT_GT(minus.chi2, paper.chi2);
}

// v0 fixed: one parameter; lambda's error includes gamma's (lambda = gamma ell, independent errors).
TEST(RtTransformFit, FixedV0AndGammaErrorPropagation) {
  std::mt19937_64 rng(25);
  const Profile p = synthetic(RtForm::paper, kLambda, 0.002, 0.002, rng);
  RtFitSetup s = setup();
  s.fit_v0 = false;
  s.v0 = kV0;
  s.gamma = {kGamma, 0.005};
  const RtFormFit fit = fit_rt_form(RtForm::paper, p.x, p.R, p.sigma, s);
  ASSERT_EQ(fit.status, RtFitStatus::ok) << fit.message;
  EXPECT_EQ(fit.k, 1);
  EXPECT_EQ(fit.fit.k, 1);
  EXPECT_EQ(fit.v0.value, kV0);
  EXPECT_NEAR(fit.lambda.error, std::hypot(kGamma * fit.ell.error, fit.ell.value * 0.005), 1e-15);
  EXPECT_LT(std::abs(fit.ell.value - kLambda / kGamma), 4.0 * fit.ell.error);
}

TEST(RtTransformFit, BadInputThrows) {
  std::mt19937_64 rng(26);
  const Profile p = synthetic(RtForm::paper, kLambda, 0.002, 0.002, rng);
  RtFitSetup s = setup();
  s.Q = 0.0;
  EXPECT_THROW(fit_rt_form(RtForm::paper, p.x, p.R, p.sigma, s), std::invalid_argument);
  s = setup();
  s.gamma = {-1.0, 0.0};
  EXPECT_THROW(fit_rt_form(RtForm::paper, p.x, p.R, p.sigma, s), std::invalid_argument);
  s = setup();
  s.fit_v0 = false;
  EXPECT_THROW(fit_rt_form(RtForm::paper, p.x, p.R, p.sigma, s), std::invalid_argument);
  s = setup();
  s.x_lo = 50.0;
  s.x_hi = 51.0;
  EXPECT_THROW(fit_rt_form(RtForm::paper, p.x, p.R, p.sigma, s), std::invalid_argument);  // 1 point
  Profile bad = p;
  bad.sigma[4] = 0.0;
  EXPECT_THROW(fit_rt_form(RtForm::paper, bad.x, bad.R, bad.sigma, setup()), std::invalid_argument);
}

}  // namespace
}  // namespace silofill::compare
