#include "silofill/compare/nonlinear_fit.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_vector.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <string>

namespace silofill::compare {
namespace {

// y = A exp(-x/tau) + B on x in [0, 10], sigma = 0.05: a standard nonlinear test problem (cf. GSL's nlfit
// example) with a curved chi2 valley between A and tau.
constexpr double kA = 2.0, kTau = 3.0, kB = 0.5, kSigma = 0.05;
constexpr int kPoints = 40;

Eigen::VectorXd grid() { return Eigen::VectorXd::LinSpaced(kPoints, 0.0, 10.0); }

Eigen::VectorXd decay(const Eigen::VectorXd& x, const Eigen::VectorXd& p) {
  return (p(0) * (-x.array() / p(1)).exp() + p(2)).matrix();
}

Eigen::MatrixXd decay_jacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& p) {
  Eigen::MatrixXd J(x.size(), 3);
  const Eigen::ArrayXd e = (-x.array() / p(1)).exp();
  J.col(0) = e.matrix();
  J.col(1) = (p(0) * e * x.array() / (p(1) * p(1))).matrix();
  J.col(2).setOnes();
  return J;
}

NonlinearProblem decay_problem(std::mt19937_64& rng, bool analytic) {
  const Eigen::VectorXd x = grid();
  std::normal_distribution<double> noise(0.0, kSigma);
  NonlinearProblem pb;
  pb.y = decay(x, Eigen::Vector3d(kA, kTau, kB));
  for (Eigen::Index i = 0; i < pb.y.size(); ++i) pb.y(i) += noise(rng);
  pb.sigma = Eigen::VectorXd::Constant(kPoints, kSigma);
  pb.model = [x](const Eigen::VectorXd& p) { return decay(x, p); };
  if (analytic) pb.jacobian = [x](const Eigen::VectorXd& p) { return decay_jacobian(x, p); };
  pb.start = Eigen::Vector3d(1.0, 1.0, 0.0);
  pb.names = {"A", "tau", "B"};
  return pb;
}

bool message_has(const std::exception& e, const std::string& part) {
  return std::string(e.what()).find(part) != std::string::npos;
}

// Tolerance: for an unbiased, normally distributed estimator |p - p_true| < 4 sigma fails with probability
// 6e-5 per parameter; the seed is fixed, so the test is deterministic.
TEST(NonlinearFit, RecoversParametersWithinFourSigma) {
  std::mt19937_64 rng(2024);
  const FitResult fit = fit_nonlinear(decay_problem(rng, true));
  ASSERT_TRUE(fit.ok()) << fit.message;
  const double truth[] = {kA, kTau, kB};
  for (int j = 0; j < 3; ++j) EXPECT_LT(std::abs(fit.parameters(j) - truth[j]), 4.0 * fit.error(j)) << j;
  EXPECT_EQ(fit.points, kPoints);
  EXPECT_EQ(fit.k, 3);
  EXPECT_EQ(fit.dof, kPoints - 3);
  EXPECT_EQ(fit.index_of("tau"), 1);
  EXPECT_LT(fit.gradient_check, 1e-6);
}

// Conventions: covariance_scaled = covariance chi2/dof exactly, AIC = chi2 + 2k.
TEST(NonlinearFit, ScaledCovarianceAndAicFollowTheStatedConventions) {
  std::mt19937_64 rng(5);
  const FitResult fit = fit_nonlinear(decay_problem(rng, true));
  EXPECT_DOUBLE_EQ(fit.aic, fit.chi2 + 6.0);
  const Eigen::MatrixXd expect = fit.covariance * (fit.chi2 / fit.dof);
  EXPECT_LT((fit.covariance_scaled - expect).norm(), 1e-14 * expect.norm());
  EXPECT_NEAR(fit.error_scaled(0), fit.error(0) * std::sqrt(fit.chi2_per_dof()), 1e-14);
  EXPECT_GT(fit.p_value(), 0.0);
  EXPECT_LT(fit.p_value(), 1.0);
}

// Finite differences and every trust-region method reach the same minimum. Both minimise the same chi2 to
// xtol = 1e-10 relative; the forward-difference Jacobian has relative error ~ sqrt(eps) = 1.5e-8, which moves
// the end point and the covariance by that order; 1e-4 sigma and 1e-5 relative leave a wide margin.
TEST(NonlinearFit, FiniteDifferencesAndMethodsAgree) {
  std::mt19937_64 rng(17);
  const NonlinearProblem analytic = decay_problem(rng, true);
  NonlinearProblem fd = analytic;
  fd.jacobian = nullptr;
  const FitResult ref = fit_nonlinear(analytic);
  ASSERT_TRUE(ref.ok());
  std::vector<FitResult> others{fit_nonlinear(fd)};
  FitOptions central;
  central.central_differences = true;
  others.push_back(fit_nonlinear(fd, central));
  for (const TrustRegion m : {TrustRegion::lm_geodesic, TrustRegion::dogleg, TrustRegion::double_dogleg,
                              TrustRegion::subspace_2d}) {
    FitOptions o;
    o.method = m;
    others.push_back(fit_nonlinear(analytic, o));
  }
  for (const FitResult& f : others) {
    ASSERT_TRUE(f.ok()) << f.message;
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(f.parameters(j), ref.parameters(j), 1e-4 * ref.error(j));
      EXPECT_NEAR(f.error(j), ref.error(j), 1e-5 * ref.error(j));
    }
    EXPECT_NEAR(f.chi2, ref.chi2, 1e-8 * ref.chi2);
  }
  EXPECT_GT(others[0].function_evaluations, ref.function_evaluations);  // FD costs function calls
}

// The reported errors are right: over N = 1000 noise realisations the pulls (p - p_true)/sigma_p have mean
// 0 and standard deviation 1. The sample std of N unit normals has standard error 1/sqrt(2(N-1)) = 0.022, so
// the 10% band is 4.5 standard errors; the mean's standard error is 1/sqrt(N) = 0.032, band 4 of them (0.13).
// (The estimator's nonlinearity bias at this noise level is ~(sigma/scale)^2, far below both.)
TEST(NonlinearFit, PullsHaveUnitWidth) {
  std::mt19937_64 rng(99);
  const int N = 1000;
  const double truth[] = {kA, kTau, kB};
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
  for (int t = 0; t < N; ++t) {
    const FitResult fit = fit_nonlinear(decay_problem(rng, true));
    ASSERT_TRUE(fit.ok()) << fit.message;
    for (int j = 0; j < 3; ++j) {
      const double pull = (fit.parameters(j) - truth[j]) / fit.error(j);
      sum[j] += pull;
      sum2[j] += pull * pull;
    }
  }
  for (int j = 0; j < 3; ++j) {
    const double mean = sum[j] / N, sd = std::sqrt(sum2[j] / N - mean * mean);
    EXPECT_NEAR(mean, 0.0, 0.13) << j;
    EXPECT_NEAR(sd, 1.0, 0.10) << j;
    std::cout << "[measured] pull " << j << ": mean " << mean << " sd " << sd << "\n";
  }
}

// A model linear in its parameters: the nonlinear fit lands on the exact linear least-squares solution.
TEST(NonlinearFit, LinearModelMatchesLinearLeastSquares) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.1);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(30, 1.0, 30.0);
  Eigen::MatrixXd X(30, 2);
  X.col(0).setOnes();
  X.col(1) = x.cwiseInverse();
  Eigen::VectorXd y = X * Eigen::Vector2d(0.9, -1.6);
  for (Eigen::Index i = 0; i < y.size(); ++i) y(i) += noise(rng);
  const Eigen::VectorXd s = Eigen::VectorXd::Constant(30, 0.1);
  const FitResult lin = fit_linear_model(X, y, s, {"v0", "a"});
  NonlinearProblem pb;
  pb.y = y;
  pb.sigma = s;
  pb.model = [X](const Eigen::VectorXd& p) { return Eigen::VectorXd(X * p); };
  pb.start = Eigen::Vector2d(0.0, 0.0);
  const FitResult nl = fit_nonlinear(pb);
  ASSERT_TRUE(nl.ok());
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(nl.parameters(j), lin.parameters(j), 1e-6 * lin.error(j));
    EXPECT_NEAR(nl.error(j), lin.error(j), 1e-6 * lin.error(j));
  }
  EXPECT_EQ(lin.k, 2);
  EXPECT_DOUBLE_EQ(lin.aic, lin.chi2 + 4.0);
  EXPECT_EQ(nl.names[0], "p0");
}

// A minimum on the edge of the model's domain: m = sqrt(p0) + p1 x (domain p0 >= 0) fitted to data whose
// unrestricted best intercept is negative. Trial steps to p0 < 0 are rejected, the fit ends pressed
// against p0 = 0 and says so instead of crashing or returning a point outside the domain.
TEST(NonlinearFit, DomainEdgeIsReportedNotCrossed) {
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(20, 0.0, 1.0);
  NonlinearProblem pb;
  pb.y = (x.array() - 0.3).matrix();
  pb.sigma = Eigen::VectorXd::Constant(20, 0.01);
  pb.model = [x](const Eigen::VectorXd& p) {
    if (p(0) < 0.0) throw OutsideModelDomain("p0 < 0");
    return Eigen::VectorXd((std::sqrt(p(0)) + p(1) * x.array()).matrix());
  };
  pb.jacobian = [x](const Eigen::VectorXd& p) {
    Eigen::MatrixXd J(x.size(), 2);
    J.col(0).setConstant(0.5 / std::sqrt(p(0)));
    J.col(1) = x;
    return J;
  };
  pb.start = Eigen::Vector2d(0.5, 1.0);
  const FitResult fit = fit_nonlinear(pb);
  EXPECT_GT(fit.rejected_outside_domain, 0);
  EXPECT_GE(fit.parameters(0), 0.0);
  EXPECT_LT(fit.parameters(0), 1e-3);
  EXPECT_EQ(fit.status, FitStatus::not_stationary) << fit.message;
  EXPECT_GT(fit.gradient_check, 1.0);
}

TEST(NonlinearFit, BadInputThrowsNamingTheProblem) {
  std::mt19937_64 rng(1);
  const NonlinearProblem good = decay_problem(rng, true);
  auto expect_invalid = [](const NonlinearProblem& pb, const std::string& part) {
    try {
      fit_nonlinear(pb);
      ADD_FAILURE() << "no exception, expected one mentioning '" << part << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_TRUE(message_has(e, part)) << e.what();
    }
  };
  NonlinearProblem few = good;
  few.y = good.y.head(2);
  few.sigma = good.sigma.head(2);
  expect_invalid(few, "fewer data points (2) than parameters (3)");
  NonlinearProblem zero = good;
  zero.sigma(7) = 0.0;
  expect_invalid(zero, "sigma[7] = 0 is not positive");
  NonlinearProblem negative = good;
  negative.sigma(3) = -1.0;
  expect_invalid(negative, "sigma[3] = -1 is not positive");
  NonlinearProblem nan_y = good;
  nan_y.y(5) = std::nan("");
  expect_invalid(nan_y, "y[5] is not finite");
  NonlinearProblem nan_start = good;
  nan_start.start(1) = std::nan("");
  expect_invalid(nan_start, "start parameters are not finite");
  NonlinearProblem sizes = good;
  sizes.sigma = good.sigma.head(10);
  expect_invalid(sizes, "40 data points but 10 standard errors");
  NonlinearProblem wrong_model = good;
  wrong_model.model = [](const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(3); };
  expect_invalid(wrong_model, "returned 3 values for 40 data points");
  NonlinearProblem nan_model = good;
  nan_model.model = [](const Eigen::VectorXd&) { return Eigen::VectorXd::Constant(40, std::nan("")); };
  expect_invalid(nan_model, "not finite at the start");
  NonlinearProblem outside = good;
  outside.model = [](const Eigen::VectorXd&) -> Eigen::VectorXd { throw OutsideModelDomain("below x*"); };
  expect_invalid(outside, "start is outside the model's domain: below x*");
  NonlinearProblem names = good;
  names.names = {"A"};
  expect_invalid(names, "1 parameter names given for 3 parameters");
  NonlinearProblem none = good;
  none.model = nullptr;
  expect_invalid(none, "no model function");
  FitOptions negative_xtol;
  negative_xtol.xtol = -1.0;
  EXPECT_THROW(fit_nonlinear(good, negative_xtol), std::invalid_argument);
}

// A parameter the model does not depend on is reported undetermined (infinite error), not silently zero.
TEST(NonlinearFit, UndeterminedParameterIsSingular) {
  std::mt19937_64 rng(8);
  NonlinearProblem pb = decay_problem(rng, true);
  const Eigen::VectorXd x = grid();
  pb.model = [x](const Eigen::VectorXd& p) { return decay(x, Eigen::Vector3d(p(0), p(1), 0.5)); };
  pb.jacobian = [x](const Eigen::VectorXd& p) {
    Eigen::MatrixXd J = decay_jacobian(x, Eigen::Vector3d(p(0), p(1), 0.5));
    J.col(2).setZero();
    return J;
  };
  const FitResult fit = fit_nonlinear(pb);
  EXPECT_EQ(fit.status, FitStatus::singular) << fit.message;
  EXPECT_TRUE(std::isinf(fit.error(2)));
  EXPECT_NE(fit.message.find("B not determined"), std::string::npos) << fit.message;
  EXPECT_TRUE(std::isfinite(fit.error(0)));
}

// An exception thrown by the model inside GSL's iteration crosses no C frame: it is stored and rethrown.
TEST(NonlinearFit, ModelExceptionsPropagateUnchanged) {
  std::mt19937_64 rng(1);
  NonlinearProblem pb = decay_problem(rng, true);
  int calls = 0;
  const ModelFunction inner = pb.model;
  pb.model = [&calls, inner](const Eigen::VectorXd& p) {
    if (++calls == 4) throw std::domain_error("model failure on call 4");
    return inner(p);
  };
  EXPECT_THROW(fit_nonlinear(pb), std::domain_error);
}

int custom_calls = 0;
void custom_handler(const char*, const char*, int, int) { ++custom_calls; }

// The scope replaces GSL's handler only while it lives (nested scopes included) and restores the previous
// one; inside, a GSL error is recorded, not fatal, and check() turns it into a GslError with GSL's message
// (fit_nonlinear passes every GSL status through check()).
TEST(NonlinearFit, GslErrorScopeRestoresThePreviousHandler) {
  gsl_error_handler_t* const before = gsl_set_error_handler(&custom_handler);
  {
    const GslErrorScope outer;
    {
      const GslErrorScope inner;
      gsl_vector* v = gsl_vector_alloc(3);
      gsl_vector_set_zero(v);
      EXPECT_EQ(gsl_vector_get(v, 7), 0.0);  // GSL_EINVAL "index out of range" through the handler
      gsl_vector_free(v);
      EXPECT_NE(GslErrorScope::last_message().find("index out of range"), std::string::npos)
          << GslErrorScope::last_message();
      try {
        GslErrorScope::check(GSL_EINVAL, "gsl_vector_get");
        ADD_FAILURE() << "no exception";
      } catch (const GslError& e) {
        EXPECT_TRUE(message_has(e, "gsl_vector_get: index out of range")) << e.what();
        EXPECT_EQ(e.gsl_status(), GSL_EINVAL);
      }
    }
    EXPECT_EQ(custom_calls, 0);
  }
  EXPECT_EQ(gsl_set_error_handler(before), &custom_handler);
  EXPECT_EQ(custom_calls, 0);
}

}  // namespace
}  // namespace silofill::compare
