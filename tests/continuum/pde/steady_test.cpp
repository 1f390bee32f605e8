// The grid-sequenced Newton steady solver (steady.hpp) against the transient run, the closed forms and
// the mixture's power law, and its diagnostics.
#include "silofill/continuum/pde/steady.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "silofill/continuum/mixture.hpp"
#include "silofill/continuum/monodisperse.hpp"
#include "silofill/continuum/pde/profiles.hpp"

namespace silofill::continuum::pde {
namespace {

TheoryParams mono_silo(double lambda = 0) {
  TheoryParams t;  // L = 200, v0 = 0.9, gamma = 1, theta_rep = 57 deg
  t.Q = 0.3;
  t.lambda = lambda;
  return t;
}

// Two species at theta_up = 57 deg and theta_dn = theta_up - 0.15 rad, fed half and half at Q = 0.3: closure
// A's power law with r = gamma psi L / Q = 1000 gamma.
TheoryParams closure_a_silo(double gamma) {
  TheoryParams t;
  t.gamma = gamma;
  t.mixture = MixtureParams{0.15, 0.15, 57.0 * M_PI / 180.0, 57.0 * M_PI / 180.0 - 0.15, std::nullopt};
  t.Q = 0.3;
  return t;
}

double max_rel_R_error(const PdeProfiles& pr, const TheoryParams& t) {
  double e = 0;
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    if (pr.x[k] < 1.0) continue;
    const double exact = conservative_R(pr.x[k], t.Q, t.v0, t.L, t.lambda, t.gamma);
    e = std::max(e, std::abs(pr.R[k] / exact - 1));
  }
  return e;
}

// The upwind steady state equals the closed form at the faces (physics.md §3 case 18), so what is left is
// the solver's own error: Newton drives the residual to ~1e-12, far below the transient's steady_tol.
TEST(PdeSteady, NewtonReachesTheClosedFormOnEveryLevel) {
  for (double lambda : {0.0, 2.0}) {
    const TheoryParams t = mono_silo(lambda);
    PdeParams d;
    d.N = 400;
    d.steady_tol = 1e-10;
    const SteadyResult s = solve_steady(t, d);
    ASSERT_TRUE(s.run.steady);
    ASSERT_EQ(s.levels.size(), 5u);  // 25, 50, 100, 200, 400
    EXPECT_EQ(s.levels.front().how, "pseudo-transient");
    for (std::size_t k = 1; k < s.levels.size(); ++k) {
      EXPECT_EQ(s.levels[k].how, "newton") << s.levels[k].N;
      EXPECT_LE(s.levels[k].residual, d.steady_tol);
    }
    EXPECT_EQ(s.run.problem.N, 400);
    EXPECT_LT(max_rel_R_error(profiles(s.run.problem, s.run.y), t), 1e-9) << lambda;
    // The rows of the conservative scheme sum to zero: sum dx f = 0 to round-off.
    EXPECT_LT(s.conservation_rel_err, 1e-13);
  }
}

// The same state as the time integration reaches (to the transient's steady_tol), the height constant
// included: both satisfy the mass balance of a run started from an empty silo.
TEST(PdeSteady, NewtonAgreesWithTheTransient) {
  const TheoryParams t = mono_silo();
  PdeParams d;
  d.N = 100;
  d.steady_tol = 1e-9;
  const RunResult transient = run(t, d);
  ASSERT_TRUE(transient.steady);
  const SteadyResult s = solve_steady(t, d);
  ASSERT_TRUE(s.run.steady);
  const Problem& p = s.run.problem;
  double dR = 0, dh = 0;
  for (int i = 0; i < p.N; ++i) {
    const auto h = static_cast<std::size_t>(p.h_index(i)), R = static_cast<std::size_t>(p.R_index(i, 0));
    dR = std::max(dR, std::abs(s.run.y[R] - transient.y[R]) / (t.Q / t.v0));
    dh = std::max(dh, std::abs(s.run.y[h] - transient.y[h]) / t.L);
  }
  // The transient stops at a residual of 1e-9 Q/L; measured differences are 6e-11 (R) and 3e-12 (h).
  // 1e-8 leaves the slow height modes a factor of 10 over the stopping residual and fails for a Newton
  // that stopped early (its residual would be 1e-9 at best) or a wrong height constant (O(1)).
  std::printf("Newton vs transient (N = 100): max dR = %.3g Q/v0, max dh = %.3g L\n", dR, dh);
  EXPECT_LT(dR, 1e-8);
  EXPECT_LT(dh, 1e-8);
}

// Two species, closure A: the power law's exponent r = gamma psi L / Q from the Newton state (the 1% of
// the issue; the transient test in mixture_run_test.cpp checks the same from an empty silo).
TEST(PdeSteady, NewtonClosureAPowerLaw) {
  const TheoryParams t = closure_a_silo(0.003);
  PdeParams d;
  d.N = 400;
  d.closure = Closure::A;
  d.R_c = 1e-4;
  d.steady_tol = 1e-9;
  const SteadyResult s = solve_steady(t, d);
  ASSERT_TRUE(s.run.steady);
  const PdeProfiles pr = profiles(s.run.problem, s.run.y);
  const double r = closure_a_exponent(t.gamma, 0.15, t.L, t.Q);
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    if (pr.x[k] < 10.0) continue;
    const MixtureFractions m = mixture_fractions(pr.x[k], t.L, 0.15, 0.15, r);
    EXPECT_NEAR(pr.R_up[k] / pr.R[k], m.f_up, 0.01) << pr.x[k];  // as in mixture_run_test.cpp
  }
}

// One species with MUSCL: the steady state equals the closed forms at every centre profiles() lists (R
// and theta, measured 3e-14), as with upwind at the faces. Cell 1, whose reconstruction is first order and
// whose values are those of its left face (R 1/3 low and theta 0.6 rad off at its centre), is not listed.
TEST(PdeSteady, MusclProfilesAreExactAtEveryListedCentre) {
  const TheoryParams t = mono_silo();
  PdeParams d;
  d.N = 400;
  d.scheme = Scheme::muscl;
  d.steady_tol = 1e-11;
  const SteadyResult s = solve_steady(t, d);
  ASSERT_TRUE(s.run.steady);
  const PdeProfiles pr = profiles(s.run.problem, s.run.y);
  ASSERT_EQ(pr.located, "centres");
  ASSERT_EQ(pr.x.front(), s.run.problem.xc[2]);
  double eR = 0, etheta = 0;
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    eR = std::max(eR, std::abs(pr.R[k] / conservative_R(pr.x[k], t.Q, t.v0, t.L, 0.0, t.gamma) - 1));
    etheta = std::max(etheta,
                      std::abs(pr.theta[k] - conservative_theta(pr.x[k], t.theta_rep, t.v0, 0.0, t.gamma)));
  }
  std::printf("MUSCL at the centres: max rel. error of R %.3g, of theta %.3g rad\n", eR, etheta);
  EXPECT_LT(eR, 1e-10);
  EXPECT_LT(etheta, 1e-10);
}

// Issue 18 item 3: the mixture converges at its scheme's order. Closure A's steady state against the
// closed form f_up(x) of Eqs. 4-7, the largest error of R_up/R on x >= 0.1 L (the inner zone is left out),
// N = 100, 200, 400. The upwind scheme is first order here (measured 0.99, 0.99): for one species its
// steady state is exact at the faces, as the flux balance v R_i = Q x_{i-1/2}/L telescopes, so only the
// interpolation between faces is left and the error looks like dx^2; the composition has no such identity.
// MUSCL is second order (measured 1.88, 1.90): until 2026-12-20 its pouring cell passed its own value on as
// the face value, an O(dx) error in that cell that made MUSCL first order in this norm (1.00, 1.00).
TEST(PdeSteady, MixtureConvergesAtTheSchemesOrder) {
  const TheoryParams t = closure_a_silo(0.003);
  const double r = closure_a_exponent(t.gamma, 0.15, t.L, t.Q);
  for (Scheme scheme : {Scheme::upwind, Scheme::muscl}) {
    double e[3];
    for (int k = 0; k < 3; ++k) {
      PdeParams d;
      d.N = 100 << k;
      d.scheme = scheme;
      d.closure = Closure::A;
      d.R_c = 1e-4;
      d.steady_tol = 1e-10;
      const SteadyResult s = solve_steady(t, d);
      ASSERT_TRUE(s.run.steady);
      const PdeProfiles pr = profiles(s.run.problem, s.run.y);
      e[k] = 0;
      for (std::size_t j = 0; j < pr.x.size(); ++j)
        if (pr.x[j] >= 0.1 * t.L)
          e[k] = std::max(
              e[k], std::abs(pr.R_up[j] / pr.R[j] - mixture_fractions(pr.x[j], t.L, 0.15, 0.15, r).f_up));
    }
    const double order[2] = {std::log2(e[0] / e[1]), std::log2(e[1] / e[2])};
    std::printf("%s: max |f_up - f_up*| %.3e %.3e %.3e, orders %.3f %.3f\n", to_string(scheme).data(), e[0],
                e[1], e[2], order[0], order[1]);
    for (double o : order) EXPECT_GE(o, scheme == Scheme::upwind ? 0.9 : 1.8) << to_string(scheme);
  }
}

// Hard case 13: r = 3, so r f > 1 near the pouring wall (f(L) = Q_up/Q = 1/2) and closure A erodes dn
// there: Phi_dn = (1 - r f)(1 - f) < 0 for f > 1/3 (Eqs. 6-7). The PDE stays stable and reproduces it, the
// sign included.
TEST(PdeSteady, ClosureAWithRAboveOneErodesDnNearThePouringWall) {
  const TheoryParams t = closure_a_silo(0.03);  // r = gamma psi L / Q = 0.03 * 0.15 * 200 / 0.3 = 3
  PdeParams d;
  d.N = 400;
  d.closure = Closure::A;
  d.R_c = 1e-4;
  d.steady_tol = 1e-9;
  const SteadyResult s = solve_steady(t, d);
  ASSERT_TRUE(s.run.steady);
  const PdeProfiles pr = profiles(s.run.problem, s.run.y);
  const double r = closure_a_exponent(t.gamma, 0.15, t.L, t.Q);
  ASSERT_NEAR(r, 3.0, 1e-12);
  bool negative = false;
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    if (pr.x[k] < 10.0) continue;
    const MixtureFractions m = mixture_fractions(pr.x[k], t.L, 0.15, 0.15, r);
    EXPECT_NEAR(pr.phi_dn[k], m.phi_dn, 0.02) << pr.x[k];  // as for r = 0.3 (mixture_run_test.cpp)
    if (pr.phi_dn[k] < -0.05) negative = true;
  }
  EXPECT_TRUE(negative);  // Phi_dn(L) = (1 - 3/2)/2 = -0.25
}

// Hard case 9: with theory.slope = tan the exchange sees theta = arctan(dh/dx). The angle profile is the
// same closed form (the theory is written in theta), so the heights differ: dh/dx = tan(theta), 1.54 rather
// than 0.995 at theta_rep = 57 deg. Both at the faces, to Newton's precision.
TEST(PdeSteady, TangentSlopeGivesTheSameAngleAndSteeperHeights) {
  TheoryParams t = mono_silo();
  t.slope = SlopeModel::tangent;
  PdeParams d;
  d.N = 200;
  d.steady_tol = 1e-11;
  const SteadyResult s = solve_steady(t, d);
  ASSERT_TRUE(s.run.steady);
  const Problem& p = s.run.problem;
  const PdeProfiles pr = profiles(p, s.run.y);
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    if (pr.x[k] < 1.0) continue;
    const double exact = thin_flow_theta(pr.x[k], t.theta_rep, t.v0, t.gamma);
    EXPECT_NEAR(pr.theta[k], exact, 1e-9) << pr.x[k];
    const int i = static_cast<int>(k) + 1;  // profile row k is the face x_{i-1/2} of cell i
    const double slope = (s.run.y[static_cast<std::size_t>(p.h_index(i))] -
                          s.run.y[static_cast<std::size_t>(p.h_index(i - 1))]) /
                         (p.xc[static_cast<std::size_t>(i)] - p.xc[static_cast<std::size_t>(i) - 1]);
    EXPECT_NEAR(slope, std::tan(exact), 1e-8 * (1 + std::abs(std::tan(exact)))) << pr.x[k];
  }
}

TEST(PdeSteady, GeometricGridSequencesWithScaledWallCell) {
  const TheoryParams t = mono_silo();
  PdeParams d;
  d.N = 200;
  d.grid = Grid::geometric;
  d.dx_wall = 1e-2;
  d.steady_tol = 1e-10;
  const SteadyResult s = solve_steady(t, d);
  ASSERT_TRUE(s.run.steady);
  EXPECT_NEAR(s.run.problem.dx[0], 1e-2, 1e-12);
  EXPECT_LT(max_rel_R_error(profiles(s.run.problem, s.run.y), t), 1e-9);
}

// The wall cell (exchange.cpp's [CHOICE]): whatever reaches it deposits at v0 R_0 / dx_0, so in the steady
// state, where it rises at Q/L like every cell, R_0 = Q x_{1/2} / (v0 L): the flux through its face over v0,
// for every exchange model, velocity law, diffusion and grid. Newton's residual (1e-12) is the error.
TEST(PdeSteady, WallCellHoldsTheFluxThroughItsFace) {
  struct Case {
    const char* name;
    TheoryParams t;
    PdeParams d;
  };
  std::vector<Case> cases;
  cases.push_back({"thin", mono_silo(), {}});
  cases.push_back({"thin lambda = 2", mono_silo(2.0), {}});
  TheoryParams thick = mono_silo();
  thick.flow = FlowModel::thick;
  thick.theta_n = thick.theta_rep;
  cases.push_back({"thick", thick, {}});
  PdeParams diffusive;
  diffusive.D = 0.5;
  cases.push_back({"diffusion", mono_silo(), diffusive});
  PdeParams geometric;
  geometric.grid = Grid::geometric;
  geometric.dx_wall = 0.01;
  cases.push_back({"geometric", mono_silo(), geometric});
  TheoryParams mix = mono_silo();
  mix.gamma = 0.003;
  mix.mixture = MixtureParams{0.15, 0.15, mix.theta_rep, mix.theta_rep - 0.15, std::nullopt};
  PdeParams closure_a;
  closure_a.R_c = 1e-4;
  cases.push_back({"closure A", mix, closure_a});
  for (Case& c : cases) {
    c.d.N = 100;
    c.d.steady_tol = 1e-11;
    std::printf("wall cell: %s\n", c.name);
    const SteadyResult s = solve_steady(c.t, c.d);
    ASSERT_TRUE(s.run.steady) << c.name;
    const Problem& p = s.run.problem;
    double R0 = 0;
    for (int k = 0; k < p.species; ++k) R0 += s.run.y[static_cast<std::size_t>(p.R_index(0, k))];
    EXPECT_NEAR(R0 / (p.Q * p.xf[1] / (p.v0 * p.L)), 1.0, 1e-9) << c.name;
  }
}

TEST(PdeSteady, NonConservativeFormIsRefusedWithTheKey) {
  PdeParams d;
  d.advection = Advection::nonconservative;
  try {
    solve_steady(mono_silo(), d);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("continuum.method"), std::string::npos) << e.what();
  }
}

// Carrying a state between grids is exact for profiles linear in x, beyond the outermost centres too
// (extrapolated), except that R is clipped at 0.
TEST(PdeSteady, InterpolationIsExactForLinearProfiles) {
  TheoryParams t = mono_silo();
  PdeParams coarse, fine;
  coarse.N = 25;
  fine.N = 100;
  const Problem a = make_problem(t, coarse), b = make_problem(t, fine);
  ASSERT_LT(b.xc.front(), a.xc.front());
  ASSERT_GT(b.xc.back(), a.xc.back());
  const double x_zero = 3.0;  // R = 0.01 (x - x_zero): negative in the first fine cell (x = 1)
  std::vector<double> y(static_cast<std::size_t>(a.size()));
  for (int i = 0; i < a.N; ++i) {
    y[static_cast<std::size_t>(a.h_index(i))] = 3.0 - 0.5 * a.xc[static_cast<std::size_t>(i)];
    y[static_cast<std::size_t>(a.R_index(i, 0))] = 0.01 * (a.xc[static_cast<std::size_t>(i)] - x_zero);
  }
  const std::vector<double> z = interpolate_state(a, y, b);
  for (int i = 0; i < b.N; ++i) {
    const double x = b.xc[static_cast<std::size_t>(i)];
    EXPECT_NEAR(z[static_cast<std::size_t>(b.h_index(i))], 3.0 - 0.5 * x, 1e-12) << x;
    EXPECT_NEAR(z[static_cast<std::size_t>(b.R_index(i, 0))], std::max(0.0, 0.01 * (x - x_zero)), 1e-14) << x;
  }
}

// The level fallback: with lambda > 0 Newton's Jacobian can be singular at the interpolated start on the
// finer grids (the rolling speed is cut at 0 near the wall, where v = v0 gamma x/(gamma x + lambda) is
// small), and each such grid is finished by the pseudo-transient. gamma = 0.01 with lambda = 2 (an inner zone
// of half the silo) fails from N = 50 on, lambda = 20 from N = 100 on. Both still reach the closed form.
TEST(PdeSteady, LevelsWhereNewtonFailsAreFinishedByThePseudoTransient) {
  struct Case {
    double gamma, lambda;
  };
  for (const Case& c : {Case{0.01, 2.0}, Case{1.0, 20.0}}) {
    TheoryParams t = mono_silo(c.lambda);
    t.gamma = c.gamma;
    PdeParams d;
    d.N = 200;
    d.steady_tol = 1e-10;
    const SteadyResult s = solve_steady(t, d);
    ASSERT_TRUE(s.run.steady) << c.lambda;
    EXPECT_EQ(s.levels.front().how, "pseudo-transient");
    EXPECT_EQ(s.levels.back().how.rfind("pseudo-transient-fallback (KIN_", 0), 0u) << s.levels.back().how;
    EXPECT_LT(max_rel_R_error(profiles(s.run.problem, s.run.y), t), 1e-8) << c.lambda;
  }
}

}  // namespace
}  // namespace silofill::continuum::pde
