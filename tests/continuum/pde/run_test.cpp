// One species from an empty silo to the detected steady state (run.hpp), against the closed forms of
// monodisperse.hpp and the implicit R_t solver (rt_equation.hpp). Compared where the upwind scheme's
// values live, at the faces (physics.md §3 case 18): there the discrete steady state equals the closed
// form exactly, so the only error left is the distance from steady state and the integration tolerance.
#include "silofill/continuum/pde/run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "silofill/continuum/monodisperse.hpp"
#include "silofill/continuum/pde/profiles.hpp"
#include "silofill/continuum/rt_equation.hpp"
#include "silofill/continuum/sundials_check.hpp"

namespace silofill::continuum::pde {
namespace {

TheoryParams paper_silo() {
  TheoryParams t;  // L = 200, Q = 0.3, v0 = 0.9, gamma = 1
  t.theta_rep = 57.0 * M_PI / 180.0;
  return t;
}

PdeParams numerics(int N) {
  PdeParams d;
  d.N = N;
  d.rtol = 1e-8;
  d.steady_tol = 1e-8;
  return d;
}

struct Errors {
  double R = 0, theta = 0;
};

// Largest relative errors over the faces with x >= x_min (the outer region; theory.x_min = 1).
template <class RofX, class ThetaOfX>
Errors errors(const RunResult& r, RofX R, ThetaOfX theta, double x_min = 1.0) {
  const PdeProfiles pr = profiles(r.problem, r.y);
  Errors e;
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    if (pr.x[k] < x_min) continue;
    e.R = std::max(e.R, std::abs(pr.R[k] / R(pr.x[k]) - 1));
    e.theta = std::max(e.theta, std::abs(pr.theta[k] / theta(pr.x[k]) - 1));
  }
  return e;
}

// Steady to 1e-8 of Q/L with rtol 1e-8: the residual/relaxation estimate gives errors of ~1e-7 relative
// (measured: 4e-8 in R, 1e-8 in theta at N = 100); 1e-6 is an order above that and three orders below
// the 1e-3 that a cell-centre comparison or a wrong boundary flux would give.
TEST(PdeRun, ThinFlowConstantVelocityReachesClosedFormAtFaces) {
  const TheoryParams t = paper_silo();
  const RunResult r = run(t, numerics(100));
  ASSERT_TRUE(r.steady);
  EXPECT_TRUE(r.finite);
  const Errors e = errors(
      r, [&](double x) { return thin_flow_R(x, t.Q, t.v0, t.L); },
      [&](double x) { return thin_flow_theta(x, t.theta_rep, t.v0, t.gamma); });
  EXPECT_LT(e.R, 1e-6);
  EXPECT_LT(e.theta, 1e-6);
  // The toe reached the far wall before the steady state was declared (hard case 16).
  EXPECT_EQ(r.samples.back().front_x, 0.0);
}

// The invariant sum (h + R) dx = Q t holds to round-off at every sample: the terms balance exactly for
// any state (terms_test) and Newton keeps linear invariants. 1e-10 is the bound; the measured
// value is ~1e-12.
TEST(PdeRun, MassBalanceHoldsAtAllTimesForConservativeForms) {
  TheoryParams t = paper_silo();
  for (double lambda : {0.0, 0.1}) {
    t.lambda = lambda;
    const RunResult r = run(t, numerics(100));
    EXPECT_LT(r.mass_balance_rel_err, 1e-10) << lambda;
    EXPECT_GT(r.R_min, -1e-10 * t.Q / t.v0) << lambda;  // R >= 0 up to the integrator's atol
  }
}

TEST(PdeRun, ConservativeVelocityCorrectionReachesClosedForm) {
  TheoryParams t = paper_silo();
  t.lambda = 0.1;
  const RunResult r = run(t, numerics(100));
  ASSERT_TRUE(r.steady);
  const Errors e = errors(
      r, [&](double x) { return conservative_R(x, t.Q, t.v0, t.L, t.lambda, t.gamma); },
      [&](double x) { return conservative_theta(x, t.theta_rep, t.v0, t.lambda, t.gamma); });
  EXPECT_LT(e.R, 1e-6);
  EXPECT_LT(e.theta, 1e-6);
}

// Thick flow: R unchanged, theta uniform = theta_n - Q/(gamma L) wherever R > R_c. Below R_c (x < R_c v
// L/Q = 0.6 here) the crossover changes theta, so compare for x >= 4.
TEST(PdeRun, ThickFlowHasUniformAngle) {
  TheoryParams t = paper_silo();
  t.flow = FlowModel::thick;
  t.theta_n = 0.9;
  PdeParams d = numerics(50);  // thick flow's transient takes ~10x the steps of thin flow
  d.R_c = 1e-3;
  const RunResult r = run(t, d);
  ASSERT_TRUE(r.steady);
  const Errors e = errors(
      r, [&](double x) { return thin_flow_R(x, t.Q, t.v0, t.L); },
      [&](double) { return thick_flow_theta(t.theta_n, t.Q, t.gamma, t.L); }, 4.0);
  EXPECT_LT(e.R, 1e-6);
  EXPECT_LT(e.theta, 1e-6);
  EXPECT_LT(r.mass_balance_rel_err, 1e-10);
}

// With the exchange pinned to Q/L, the non-conservative form's steady state solves v(theta) R' = Q/L with
// R(L) = Q/v0: the implicit R_t equation in the minus form (lambda < 0: one root everywhere). The upwind
// scheme is first order, so the error must fall by ~2 when N doubles (1.8 ... 2.2 allows for the
// O(dx^2) part) and be below 1% at N = 400 (measured ~0.1%).
TEST(PdeRun, PinnedNonConservativeMatchesImplicitRtSolver) {
  TheoryParams t = paper_silo();
  t.lambda = -5.0;  // kappa = -0.025
  RtProblem rt{t.Q, t.L, t.v0, t.lambda, t.gamma, RtForm::minus};
  double err[2];
  for (int k = 0; k < 2; ++k) {
    PdeParams d = numerics(k == 0 ? 200 : 400);
    d.advection = Advection::nonconservative;
    d.exchange = Exchange::pinned;
    // From an empty silo the pinned exchange would take Q/L out of cells that hold nothing; start from a
    // positive, wrong profile (linear plus 20%) instead and let the run find the steady state.
    const Problem p = make_problem(t, d);
    std::vector<double> y0(static_cast<std::size_t>(p.size()), 0.0);
    for (int i = 0; i < p.N; ++i)
      y0[static_cast<std::size_t>(p.R_index(i, 0))] =
          t.Q / t.v0 * (0.2 + p.xf[static_cast<std::size_t>(i)] / t.L);
    const RunResult r = run(t, d, {}, &y0);
    ASSERT_TRUE(r.steady) << d.N;
    const PdeProfiles pr = profiles(r.problem, r.y);
    err[k] = 0;
    for (std::size_t i = 0; i < pr.x.size(); ++i) {
      if (pr.x[i] < 1.0) continue;
      const Root root = solve_rt(rt, pr.x[i]);
      ASSERT_EQ(root.status, RootStatus::ok);
      err[k] = std::max(err[k], std::abs(pr.R[i] / root.value - 1));
    }
  }
  EXPECT_LT(err[1], 1e-2);
  EXPECT_GT(err[0] / err[1], 1.8);
  EXPECT_LT(err[0] / err[1], 2.2);
}

// A given start with R a round-off below 0 (what CVODE's constraint R >= 0 leaves within its tolerance,
// and what grid sequencing handed on: mixture-B's Newton overlay failed with CV_ILL_INPUT, "y0 fails to
// satisfy constraints") starts, with those R read as 0, and gives the run from the clipped start.
TEST(PdeRun, StartWithRoundOffNegativeRollingLayerIsClippedToZero) {
  const TheoryParams t = paper_silo();
  const PdeParams d = numerics(50);
  const Problem p = make_problem(t, d);
  std::vector<double> y0(static_cast<std::size_t>(p.size()), 0.0);
  for (int i = 0; i < p.N; ++i)
    y0[static_cast<std::size_t>(p.R_index(i, 0))] = t.Q / t.v0 * p.xf[static_cast<std::size_t>(i)] / t.L;
  std::vector<double> clipped = y0;
  y0[static_cast<std::size_t>(p.R_index(3, 0))] = -1e-18;
  clipped[static_cast<std::size_t>(p.R_index(3, 0))] = 0.0;
  RunResult a, b;
  ASSERT_NO_THROW(a = run(t, d, {}, &y0));
  b = run(t, d, {}, &clipped);
  EXPECT_TRUE(a.steady);
  EXPECT_EQ(a.y, b.y);
}

// continuum.positivity: with the integrator's constraint R >= 0, SUNDIALS's constraint handling moves the
// state and the mass balance breaks at a loose absolute tolerance; with the fluxes alone keeping R >= 0 the
// semi-discrete equations conserve mass to round-off, whatever the sign of R, and the steady state is the
// same closed form. Issue 18's problem (gamma = 0.05, theta_rep = 1 rad) at N = 100, rtol 1e-4, atol 1e-9.
TEST(PdeRun, PositivityByTheFluxesKeepsTheMassBalanceAtLooseTolerances) {
  TheoryParams t;
  t.gamma = 0.05;
  t.theta_rep = 1.0;
  PdeParams d;
  d.N = 100;
  d.rtol = 1e-4;
  d.atol = 1e-9;
  d.steady_tol = 1e-7;
  d.positivity = Positivity::fluxes;
  const RunResult fluxes = run(t, d);
  ASSERT_TRUE(fluxes.steady);
  EXPECT_LT(fluxes.mass_balance_rel_err, 1e-14);
  const Errors e = errors(
      fluxes, [&](double x) { return thin_flow_R(x, t.Q, t.v0, t.L); },
      [&](double x) { return thin_flow_theta(x, t.theta_rep, t.v0, t.gamma); }, 20.0);
  EXPECT_LT(e.R, 1e-6);  // the bound of ThinFlowConstantVelocityReachesClosedFormAtFaces below
  // Why the choice exists (2.2e-10 on 2026-12-20): should SUNDIALS ever keep the balance under its
  // constraint, this fails and the default can be reconsidered.
  d.positivity = Positivity::constraint;
  const RunResult constrained = run(t, d);
  ASSERT_TRUE(constrained.steady);
  EXPECT_GT(constrained.mass_balance_rel_err, 1e-12);
  std::printf("mass balance at atol 1e-9: %.3g with the constraint, %.3g without\n",
              constrained.mass_balance_rel_err, fluxes.mass_balance_rel_err);
}

// The non-conservative form with v(theta) does not conserve mass (physics.md §3 case 5); the run must
// say so rather than hide it.
TEST(PdeRun, NonConservativeFormReportsItsMassLoss) {
  TheoryParams t = paper_silo();
  t.lambda = 0.1;
  PdeParams d = numerics(100);
  d.advection = Advection::nonconservative;
  const RunResult r = run(t, d);
  EXPECT_TRUE(r.finite);
  EXPECT_GT(r.mass_balance_rel_err, 1e-3);
}

// The step budget (PdeParams::max_steps, issue 17): a run that would need more time steps ends with a
// SundialsError that gives the budget, whether it runs out at a sample or inside one advance; a
// budget the run does not reach changes nothing, bit for bit.
TEST(PdeRun, StepBudgetEndsTheRunWithAMessageAndOtherwiseChangesNothing) {
  const TheoryParams t = paper_silo();
  PdeParams d = numerics(100);
  const RunResult free = run(t, d);
  ASSERT_TRUE(free.steady);
  const long needed = free.stats.steps;
  d.max_steps = 10 * needed;
  const RunResult bounded = run(t, d);
  EXPECT_EQ(bounded.y, free.y);
  EXPECT_EQ(bounded.stats.steps, needed);
  for (const long budget : {needed / 2, 10L}) {  // 10: inside the first advance
    d.max_steps = budget;
    try {
      (void)run(t, d);
      ADD_FAILURE() << "a run over its budget of " << budget << " steps ended normally";
    } catch (const SundialsError& e) {
      EXPECT_NE(std::string(e.what()).find("no steady state within the step budget of " +
                                           std::to_string(budget) + " time steps"),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace silofill::continuum::pde
