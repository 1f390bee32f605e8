// Hard cases of physics.md §3 that concern the PDE: each runs the integration and asserts stability (finite,
// R >= 0 up to atol, mass balance) or a clear diagnostic. Case 2/10 (stiff crossover, gamma/R_c = 1e3) is
// PdeRun.ThickFlowHasUniformAngle; case 5 is PdeRun.NonConservativeFormReportsItsMassLoss.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "silofill/continuum/pde/profiles.hpp"
#include "silofill/continuum/pde/run.hpp"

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

// Problems without a discretisation are reported, naming the key.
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
