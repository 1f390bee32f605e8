// Assembled profiles against the closed forms of physics.md §2.1 and the mixture of §2.3.
#include "silofill/continuum/theory_profiles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "silofill/continuum/height_profile.hpp"
#include "silofill/continuum/monodisperse.hpp"

namespace silofill::continuum {
namespace {

TheoryParams base() {
  TheoryParams p;
  p.L = 200.0;
  p.Q = 0.3;
  p.v0 = 0.9;
  p.gamma = 1.0;
  p.theta_rep = 57.0 * std::numbers::pi / 180.0;
  p.points = 101;
  return p;
}

TEST(TheoryProfiles, ConstantVelocityMatchesEquationOne) {
  const TheoryParams p = base();
  const TheoryProfiles t = compute_theory_profiles(p);
  ASSERT_EQ(t.x.size(), 101u);
  EXPECT_DOUBLE_EQ(t.x.front(), p.x_min);
  EXPECT_EQ(t.x.back(), p.L);
  for (std::size_t i = 0; i < t.x.size(); ++i) {
    EXPECT_NEAR(t.R[i], thin_flow_R(t.x[i], p.Q, p.v0, p.L), 1e-15);
    EXPECT_NEAR(t.theta[i], thin_flow_theta(t.x[i], p.theta_rep, p.v0, p.gamma), 1e-13);
    EXPECT_NEAR(t.h[i], thin_flow_height_linear(t.x[i], p.L, p.theta_rep, p.v0, p.gamma), 1e-9);
    EXPECT_DOUBLE_EQ(t.v[i], p.v0);
  }
  EXPECT_EQ(t.h.back(), 0.0);
}

TEST(TheoryProfiles, ConservativeVelocityCorrection) {
  TheoryParams p = base();
  p.lambda = 0.1;
  p.rt_form = RtForm::conservative;
  const TheoryProfiles t = compute_theory_profiles(p);
  for (std::size_t i = 0; i < t.x.size(); ++i) {
    EXPECT_NEAR(t.R[i], conservative_R(t.x[i], p.Q, p.v0, p.L, p.lambda, p.gamma), 1e-15);
    EXPECT_NEAR(t.theta[i], conservative_theta(t.x[i], p.theta_rep, p.v0, p.lambda, p.gamma), 1e-13);
    EXPECT_NEAR(t.v[i], conservative_velocity(t.x[i], p.v0, p.lambda, p.gamma), 1e-13);
    EXPECT_NEAR(t.v[i] * t.R[i], p.Q * t.x[i] / p.L, 1e-15);  // the flux is exactly Q x/L
  }
}

TEST(TheoryProfiles, ThickFlowHasUniformAngleAndLinearHeight) {
  TheoryParams p = base();
  p.flow = FlowModel::thick;
  p.theta_n = p.theta_rep;
  const TheoryProfiles t = compute_theory_profiles(p);
  const double theta = thick_flow_theta(p.theta_n, p.Q, p.gamma, p.L);
  for (std::size_t i = 0; i < t.x.size(); ++i) {
    EXPECT_DOUBLE_EQ(t.theta[i], theta);
    EXPECT_NEAR(t.h[i], -theta * (p.L - t.x[i]), 1e-9);
  }
}

TEST(TheoryProfiles, TangentSlopeIntegratesTanTheta) {
  TheoryParams p = base();
  p.slope = SlopeModel::tangent;
  p.theta_n = p.theta_rep;
  p.flow = FlowModel::thick;
  const TheoryProfiles t = compute_theory_profiles(p);
  const double theta = thick_flow_theta(p.theta_n, p.Q, p.gamma, p.L);
  for (std::size_t i = 0; i < t.x.size(); ++i) EXPECT_NEAR(t.h[i], -std::tan(theta) * (p.L - t.x[i]), 1e-9);
}

TEST(TheoryProfiles, MinusFormHasNoProfileBelowTurningPoint) {
  TheoryParams p = base();
  p.lambda = 30.0;  // kappa = 0.15: eta* = 0.43
  p.rt_form = RtForm::minus;
  const TheoryProfiles t = compute_theory_profiles(p);
  ASSERT_GT(t.turning_point_x, 50.0);
  for (std::size_t i = 0; i < t.x.size(); ++i) {
    if (t.x[i] < t.turning_point_x) {
      EXPECT_EQ(t.status[i], RootStatus::no_solution);
      EXPECT_TRUE(std::isnan(t.R[i]) && std::isnan(t.h[i]) && std::isnan(t.theta[i]));
    } else {
      EXPECT_EQ(t.status[i], RootStatus::ok);
      EXPECT_TRUE(std::isfinite(t.h[i]));
      EXPECT_GE(t.v[i], 0.0);  // rolling speed non-negative on the physical branch
    }
  }
}

TEST(TheoryProfiles, MixtureUsesClosureAExponentWhenNoneGiven) {
  TheoryParams p = base();
  p.mixture = MixtureParams{0.15, 0.15, p.theta_rep, p.theta_rep - 0.5, std::nullopt};
  p.gamma = 1.5e-3;
  const TheoryProfiles t = compute_theory_profiles(p);
  EXPECT_NEAR(t.r, p.gamma * 0.5 * p.L / p.Q, 1e-15);
  ASSERT_EQ(t.R_up.size(), t.x.size());
  for (std::size_t i = 0; i < t.x.size(); ++i) {
    EXPECT_NEAR(t.R_up[i] + t.R_dn[i], t.R[i], 1e-15);
    EXPECT_NEAR(t.phi_up[i] + t.phi_dn[i], 1.0, 1e-14);
  }
  EXPECT_NEAR(t.R_up.back() / t.R.back(), 0.5, 1e-15);
  p.mixture->r = 0.51;
  EXPECT_DOUBLE_EQ(compute_theory_profiles(p).r, 0.51);
}

}  // namespace
}  // namespace silofill::continuum
