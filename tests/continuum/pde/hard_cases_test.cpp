// Hard cases of physics.md §3 that concern the PDE: each runs the integration and asserts stability (finite,
// R >= 0 up to atol, mass balance) or a clear diagnostic. Case 2/10 (stiff crossover, gamma/R_c = 1e3) is
// PdeRun.ThickFlowHasUniformAngle; case 5 is PdeRun.NonConservativeFormReportsItsMassLoss.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "silofill/continuum/pde/profiles.hpp"
#include "silofill/continuum/pde/run.hpp"
#include "silofill/continuum/pde/steady.hpp"

namespace silofill::continuum::pde {
namespace {

TheoryParams paper_silo() {
  TheoryParams t;
  t.theta_rep = 57.0 * M_PI / 180.0;
  return t;
}

// Cases 1 and 2: a grid with dx = 1e-3 at the far wall resolves theta -> -inf, h ~ ln x down to x = 1e-3,
// where the exchange rate v/x is 1e3 times that at x = 1.
TEST(PdeHardCases, GeometricGridWithTinyWallCellStaysStable) {
  PdeParams d;
  d.N = 100;
  d.grid = Grid::geometric;
  d.dx_wall = 1e-3;
  d.steady_tol = 1e-8;
  const RunResult r = run(paper_silo(), d);
  EXPECT_TRUE(r.finite);
  EXPECT_TRUE(r.steady);
  EXPECT_LT(r.mass_balance_rel_err, 1e-10);  // round-off bound, as for the uniform grid
  EXPECT_GT(r.R_min, -1e-10);
}

// Case 15: 1e7 steps of growth after the steady state. In the co-moving frame the state is a fixed point,
// so the profile must not move (1e-9 relative: the integrator's atol 1e-12 Q/v0 and rtol 1e-8 over a
// stationary solution) and the mass balance must stay at round-off.
TEST(PdeHardCases, TenMillionStepsOfGrowthLoseNoPrecision) {
  PdeParams d;
  d.N = 50;
  d.steady_tol = 1e-9;
  const TheoryParams t = paper_silo();
  const RunResult first = run(t, d);
  ASSERT_TRUE(first.steady);
  RunOptions o;
  o.stop_when_steady = false;
  o.t_end = 1e7;
  const RunResult longer = run(t, d, o, &first.y);
  ASSERT_TRUE(longer.finite);
  EXPECT_EQ(longer.t, 1e7);
  EXPECT_LT(longer.mass_balance_rel_err, 1e-10);
  const PdeProfiles a = profiles(first.problem, first.y), b = profiles(longer.problem, longer.y);
  for (std::size_t k = 0; k < a.R.size(); ++k) EXPECT_NEAR(b.R[k] / a.R[k], 1.0, 1e-9) << a.x[k];
}

// Case 4: grains pour into an empty silo; R >= 0 holds all the way (constraint + fluxes on max(R, 0)).
TEST(PdeHardCases, FrontIntoEmptySiloKeepsRNonNegative) {
  PdeParams d;
  d.N = 50;
  d.scheme = Scheme::muscl;
  d.rtol = 1e-6;
  d.steady_tol = 1e-6;
  const RunResult r = run(paper_silo(), d);
  EXPECT_TRUE(r.finite);
  EXPECT_GT(r.R_min, -1e-10);
  EXPECT_LT(r.mass_balance_rel_err, 1e-10);
}

// Case 6 / lambda near the turning point, non-conservative form. With lambda > 0 the minus-form R_t equation
// has no root below x* = kappa (1 - ln kappa) L, where v(theta) = v0 + lambda (theta - theta_rep) vanishes.
// Pinned exchange: no steady state exists for any lambda > 0 (the wall cell always holds x < x*); without
// the check CVODE failed with CV_CONV_FAILURE, CV_LSETUP_FAIL or a constraint failure (lambda = 0.1 ... 4,
// measured), so make_problem refuses it naming theory.lambda and x*. Just below the turning point
// (lambda = -0.1, -1e-3: no turning point, one root everywhere) the run is stable and steady.
TEST(PdeHardCases, LambdaAtTurningPointPinnedNonConservativeIsDiagnosed) {
  TheoryParams t = paper_silo();
  PdeParams d;
  d.N = 100;
  d.advection = Advection::nonconservative;
  d.exchange = Exchange::pinned;
  for (double lambda : {1e-3, 0.1, 2.0}) {
    t.lambda = lambda;
    try {
      make_problem(t, d);
      FAIL() << "turning point accepted, lambda = " << lambda;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("theory.lambda"), std::string::npos) << what;
      EXPECT_NE(what.find("turning point"), std::string::npos) << what;
    }
  }
  for (double lambda : {-1e-3, -0.1}) {
    t.lambda = lambda;
    d.steady_tol = 1e-8;
    const Problem p = make_problem(t, d);
    std::vector<double> y0(static_cast<std::size_t>(p.size()), 0.0);
    for (int i = 0; i < p.N; ++i)
      y0[static_cast<std::size_t>(p.R_index(i, 0))] =
          t.Q / t.v0 * (0.2 + p.xf[static_cast<std::size_t>(i)] / t.L);
    const RunResult r = run(t, d, {}, &y0);
    EXPECT_TRUE(r.finite) << lambda;
    EXPECT_TRUE(r.steady) << lambda;
    EXPECT_GT(r.R_min, -1e-10) << lambda;
  }
}

// The same turning point with the dynamic exchange: the steady state would be the same v(theta) R' = Q/L,
// so none exists for x < x*. lambda = 2 (x* = 11.2): the rolling speed is cut at 0 below x*, grains stop
// and the run must stay finite with R >= 0 and report steady = false at t_max rather than a fake steady
// state.
TEST(PdeHardCases, LambdaBeyondTurningPointDynamicIsStableAndNotSteady) {
  TheoryParams t = paper_silo();
  t.lambda = 2.0;
  PdeParams d;
  d.N = 200;
  d.rtol = 1e-8;
  d.steady_tol = 1e-8;
  d.t_max = 1e6;
  d.advection = Advection::nonconservative;
  const RunResult r = run(t, d);
  EXPECT_TRUE(r.finite);
  EXPECT_FALSE(r.steady);
  EXPECT_EQ(r.t, d.t_max);
  EXPECT_GT(r.R_min, -1e-10);
}

// Problems without a discretisation are reported, naming the key.
// Case 4: a front into a region steeper than theta_rep but empty of rolling grains. Without spontaneous
// erosion nothing happens there (R stays exactly 0, h exactly what it was); with erosion above
// theta_max < slope the static grains start rolling everywhere, and the mass balance still holds.
RunResult steep_empty_pile(std::optional<double> theta_max) {
  const TheoryParams t = paper_silo();  // theta_rep = 57 deg = 0.995 rad
  PdeParams d;
  d.N = 100;
  d.theta_max = theta_max;
  d.erosion_rate = 0.05;
  RunOptions o;
  o.t_end = 20.0;  // the front (speed v0 = 0.9) covers 18 of the 200 cells' length: x > 180
  o.stop_when_steady = false;
  const Problem p = make_problem(t, d);
  std::vector<double> y0(static_cast<std::size_t>(p.size()), 0.0);
  for (int i = 0; i < p.N; ++i)
    y0[static_cast<std::size_t>(p.h_index(i))] = 1.2 * p.xc[static_cast<std::size_t>(i)];
  return run(t, d, o, &y0);
}

TEST(PdeHardCases, SteepEmptyPileIsStillWithoutErosionAndErodesWithIt) {
  const RunResult off = steep_empty_pile(std::nullopt);
  const RunResult on = steep_empty_pile(1.1);
  const Problem& p = off.problem;
  const double rise = p.Q * off.t / p.L;  // the co-moving frame's offset
  double eroded = 0, R_off = 0;
  for (int i = 0; i < p.N; ++i) {
    if (p.xf[static_cast<std::size_t>(i) + 1] > 60.0) continue;  // far ahead of the front only
    const auto h = static_cast<std::size_t>(p.h_index(i)), R = static_cast<std::size_t>(p.R_index(i, 0));
    R_off = std::max(R_off, off.y[R]);
    EXPECT_NEAR(off.y[h] + rise, 1.2 * p.xc[static_cast<std::size_t>(i)], 1e-12 * p.L);
    EXPECT_GT(on.y[R], 0.0) << p.xc[static_cast<std::size_t>(i)];
    if (i > 0) eroded += 1.2 * p.xc[static_cast<std::size_t>(i)] - (on.y[h] + rise);
  }
  // The front is at x ~ 180. Ahead of it the upwind scheme's numerical diffusion leaves a tail, and on a
  // slope above theta_rep the thin-flow exchange amplifies it (Gamma < 0); 60 cells ahead both together
  // stay below 1e-20 of Q/v0 (Poisson tail of 9 cells' travel: ~1e-26). Erosion puts e (1.2 - 1.1) t = 0.1
  // there.
  std::printf("steep empty pile: largest R ahead of the front without erosion %.3g\n", R_off);
  EXPECT_LT(R_off, 1e-20 * p.Q / p.v0);
  EXPECT_GT(eroded, 0.0);
  EXPECT_TRUE(on.finite);
  EXPECT_LT(on.mass_balance_rel_err, 1e-10);
  EXPECT_GT(on.R_min, -1e-10);
}

// Diffusion of the rolling layer (BCRE): stable and mass-conserving. The steady total flux through x is
// v R + D R' = Q x / L, so away from the far wall's boundary layer (width D/v) R = Q (x - D/v)/(v L),
// with the inflow condition v R + D R' = Q met exactly at x = L. A linear profile is exact for the upwind
// flux and the central diffusion at the faces, so what is left is the solver's error.
TEST(PdeHardCases, DiffusionKeepsTheLinearRollingLayer) {
  PdeParams d;
  d.N = 100;
  d.D = 1.0;
  d.steady_tol = 1e-8;
  const RunResult transient = run(paper_silo(), d);
  ASSERT_TRUE(transient.steady);
  EXPECT_LT(transient.mass_balance_rel_err, 1e-10);
  d.steady_tol = 1e-12;  // the closed form from the Newton solve, free of the transient's slow modes
  const RunResult r = solve_steady(paper_silo(), d).run;
  ASSERT_TRUE(r.steady);
  const PdeProfiles pr = profiles(r.problem, r.y);
  double e = 0;
  // The discrete wall layer decays by k/(v + k) = 0.36 per cell (k = D/dx = 0.5): below 1e-9 after 20
  // cells, x >= 40.
  for (std::size_t k = 0; k < pr.x.size(); ++k)
    if (pr.x[k] >= 40.0)
      e = std::max(e, std::abs(pr.R[k] / (0.3 * (pr.x[k] - 1.0 / 0.9) / (0.9 * 200.0)) - 1));
  std::printf("diffusion D = 1: max relative deviation of R from Q (x - D/v)/(v L) for x >= 40: %.3g\n", e);
  EXPECT_LT(e, 1e-8);
}

TEST(PdeHardCases, ImpossibleSettingsAreDiagnosed) {
  TheoryParams t = paper_silo();
  PdeParams d;
  d.grid = Grid::geometric;
  d.dx_wall = 1.0;  // 400 cells of width >= 1 do not fit in L = 200
  EXPECT_THROW(make_problem(t, d), std::invalid_argument);
  d = PdeParams{};
  t.mixture = MixtureParams{0.15, 0.15, 1.0, 0.9, std::nullopt};
  d.exchange = Exchange::pinned;
  try {
    make_problem(t, d);
    FAIL() << "pinned exchange accepted for a mixture";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("continuum.exchange"), std::string::npos);
  }
}

}  // namespace
}  // namespace silofill::continuum::pde
