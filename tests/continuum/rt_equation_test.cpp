// The physical R_t wrapper: forms, signs of lambda, boundary values, turning point in x.
#include "silofill/continuum/rt_equation.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace silofill::continuum {
namespace {

RtProblem problem(double lambda, RtForm form) { return RtProblem{0.3, 200.0, 0.9, lambda, 1.0, form}; }

TEST(RtEquation, SatisfiesThePrintedEquation) {
  for (RtForm form : {RtForm::paper, RtForm::minus})
    for (double lambda : {0.1, -0.1, 20.0, -20.0}) {
      const RtProblem p = problem(lambda, form);
      const double A = lambda * p.Q / (p.v0 * p.L * p.gamma);
      const double s = form == RtForm::paper ? 1.0 : -1.0;
      for (double x : {1e-6, 0.5, 3.0, 50.0, 200.0}) {
        const Root R = solve_rt(p, x);
        if (R.status != RootStatus::ok) continue;
        const double lhs = R.value + s * A * std::log(R.value * p.v0 / p.Q);
        EXPECT_NEAR(lhs, p.Q * x / (p.v0 * p.L), 1e-14 * (R.value + std::abs(A) * 30)) << x;
      }
    }
}

TEST(RtEquation, PouringWallValue) {
  for (double lambda : {0.1, -0.1, 5.0}) {
    EXPECT_NEAR(solve_rt(problem(lambda, RtForm::paper), 200.0).value, 0.3 / 0.9, 1e-15);
    EXPECT_NEAR(solve_rt(problem(lambda, RtForm::minus), 200.0).value, 0.3 / 0.9, 1e-15);
    // physics.md hard case 8: the conservative form carries the flux Q at x = L with R(L) = Q (1 + kappa)/v0
    const RtProblem c = problem(lambda, RtForm::conservative);
    EXPECT_NEAR(solve_rt(c, 200.0).value, 0.3 * (1 + c.kappa()) / 0.9, 1e-15);
  }
}

TEST(RtEquation, ConservativeIsLinear) {
  const RtProblem p = problem(0.1, RtForm::conservative);
  for (double x : {1e-300, 1.0, 77.0, 200.0})
    EXPECT_DOUBLE_EQ(solve_rt(p, x).value, p.Q * (x + p.lambda / p.gamma) / (p.v0 * p.L));
  const RtProblem negative =
      problem(-2.0, RtForm::conservative);  // v0 x/(x + lambda/gamma) diverges at x = 2
  EXPECT_EQ(solve_rt(negative, 1.0).status, RootStatus::no_solution);
  EXPECT_EQ(solve_rt(negative, 2.0).status, RootStatus::no_solution);
  EXPECT_EQ(solve_rt(negative, 2.5).status, RootStatus::ok);
  EXPECT_DOUBLE_EQ(rt_turning_point_x(negative), 2.0);
}

TEST(RtEquation, TurningPointOnlyWhereTheSignedCoefficientIsNegative) {
  EXPECT_EQ(rt_turning_point_x(problem(0.1, RtForm::paper)), 0.0);
  EXPECT_EQ(rt_turning_point_x(problem(-0.1, RtForm::minus)), 0.0);
  for (auto [lambda, form] : {std::pair{0.1, RtForm::minus}, std::pair{-0.1, RtForm::paper}}) {
    const RtProblem p = problem(lambda, form);
    const double k = std::abs(p.kappa());
    const double x_star = rt_turning_point_x(p);
    EXPECT_NEAR(x_star, p.L * k * (1 - std::log(k)), 1e-12 * x_star);
    EXPECT_EQ(solve_rt(p, 0.99 * x_star).status, RootStatus::no_solution);
    const Root at = solve_rt(p, 1.01 * x_star);
    ASSERT_EQ(at.status, RootStatus::ok);
    EXPECT_GE(at.value * p.v0 / p.Q, k);  // rho >= k: the rolling speed v0 (1 - k/rho) is non-negative
  }
}

TEST(RtEquation, ZeroLambdaIsTheLinearProfileForEveryForm) {
  for (RtForm form : {RtForm::paper, RtForm::minus, RtForm::conservative})
    for (double x : {0.25, 10.0, 200.0})
      EXPECT_DOUBLE_EQ(solve_rt(problem(0.0, form), x).value, 0.3 * x / (0.9 * 200.0));
}

}  // namespace
}  // namespace silofill::continuum
