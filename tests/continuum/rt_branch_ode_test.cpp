// CVODE follows the branch through rho(1) = 1; the algebraic solver must agree with it.
#include "silofill/continuum/rt_branch_ode.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "silofill/continuum/log_equation.hpp"
#include "silofill/continuum/sundials_check.hpp"

namespace silofill::continuum {
namespace {

TEST(RtBranchOde, AlgebraicRootLiesOnTheIntegratedBranch) {
  for (double c : {1e-6, 1e-3, 0.1, 0.5, 3.0, -1e-6, -1e-3, -0.1, -0.5}) {
    const double eta_star = log_equation_turning_point(c);
    const double eta_lo = std::max(1e-4, 1.05 * eta_star);
    std::vector<double> etas;
    for (int i = 0; i <= 40; ++i) etas.push_back(1.0 - (1.0 - eta_lo) * i / 40.0);
    const std::vector<double> integrated = integrate_log_equation_branch(c, etas);
    for (std::size_t i = 0; i < etas.size(); ++i) {
      const Root r = solve_log_equation(c, etas[i]);
      ASSERT_EQ(r.status, RootStatus::ok);
      // Integrating toward the far wall amplifies an error dC in the integration constant of
      // rho + c ln rho = eta + C into d rho/rho = dC/(rho + c): the tolerance follows that conditioning.
      const double tolerance = 1e-10 / (r.value + c);
      EXPECT_NEAR(r.value / integrated[i], 1.0, tolerance) << "c=" << c << " eta=" << etas[i];
    }
  }
}

TEST(RtBranchOde, ConvergesAsToleranceTightens) {
  const double c = -0.05;
  const std::vector<double> etas{0.5};
  const double exact = solve_log_equation(c, 0.5).value;
  const double loose = std::abs(integrate_log_equation_branch(c, etas, {1e-5, 1e-8})[0] - exact);
  const double tight = std::abs(integrate_log_equation_branch(c, etas, {1e-11, 1e-14})[0] - exact);
  EXPECT_LT(tight, loose / 100);
}

TEST(RtBranchOde, FailsLoudlyIntoTheTurningPoint) {
  const double c = -0.1;
  const double eta_star = log_equation_turning_point(c);
  EXPECT_THROW(integrate_log_equation_branch(c, {0.5 * eta_star}), SundialsError);
}

TEST(RtBranchOde, RejectsEtaOutsideUnitInterval) {
  EXPECT_THROW(integrate_log_equation_branch(0.1, {1.5}), std::invalid_argument);
  EXPECT_THROW(integrate_log_equation_branch(0.1, {0.0}), std::invalid_argument);
  EXPECT_THROW(integrate_log_equation_branch(-1.0, {0.5}), std::invalid_argument);
}

}  // namespace
}  // namespace silofill::continuum
