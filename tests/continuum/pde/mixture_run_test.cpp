// Two species (closures A and B of physics.md §2.3) from an empty silo to the steady state, against the
// paper's Eqs. 4-7 (mixture.hpp) for closure A and the exponential profile for closure B.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "silofill/continuum/mixture.hpp"
#include "silofill/continuum/pde/profiles.hpp"
#include "silofill/continuum/pde/run.hpp"

namespace silofill::continuum::pde {
namespace {

TheoryParams mixture_silo(double gamma) {
  TheoryParams t;  // L = 200, v0 = 0.9
  t.gamma = gamma;
  t.mixture = MixtureParams{0.15, 0.15, 57.0 * M_PI / 180.0, 57.0 * M_PI / 180.0 - 0.15, std::nullopt};
  t.Q = 0.3;
  return t;
}

double logit(double f) { return std::log(f / (1 - f)); }

// Least-squares slope of logit(R_up/R) against ln x over [x_lo, x_hi]: the exponent r of Eqs. 4-5.
double fitted_exponent(const PdeProfiles& pr, double x_lo, double x_hi) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    if (pr.x[k] < x_lo || pr.x[k] > x_hi) continue;
    const double X = std::log(pr.x[k]), Y = logit(pr.R_up[k] / pr.R[k]);
    n += 1, sx += X, sy += Y, sxx += X * X, sxy += X * Y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Closure A reproduces the power law with r = gamma psi L / Q = 0.3 here. The bound is 1% on the
// fitted r; the fit excludes x < 10, where R approaches R_c, and the top 10% near the pouring wall, as the
// paper does (r is ill-defined near x = L).
TEST(PdeMixture, ClosureAReproducesPowerLawExponent) {
  const TheoryParams t = mixture_silo(0.003);
  PdeParams d;
  // The upwind scheme's O(dx) error moves the fitted r by 2.4% at N = 100 (r_fit = 0.2929), so N = 400
  // (expected ~0.6%). MUSCL at N = 100 did not reach the steady state in minutes (minmod chatter).
  d.N = 400;
  d.closure = Closure::A;
  d.R_c = 1e-4;
  // The transient's tolerances set the path, not the steady state (the scheme's fixed point, within
  // steady_tol): rtol 1e-6 gives r_fit = 0.298237 where rtol 1e-8 gives 0.298236, in 39 000 steps instead
  // of 67 000 (data/scenes/continuum-closureA.toml). atol stays at its default: 1e-9 would break the mass
  // balance tested below (3e-10).
  d.rtol = 1e-6;
  // With gamma = 0.003 the heights relax slowly (tau ~ 1e6 steps at N = 400); a residual of 1e-5 of Q/L
  // leaves profile errors of ~1e-4, two orders below the 1% tested here.
  d.steady_tol = 1e-5;
  const RunResult r = run(t, d);
  ASSERT_TRUE(r.steady);
  EXPECT_LT(r.mass_balance_rel_err, 1e-10);
  const PdeProfiles pr = profiles(r.problem, r.y);
  const double r_theory = closure_a_exponent(t.gamma, 0.15, t.L, t.Q);
  EXPECT_NEAR(r_theory, 0.3, 1e-12);
  const double r_fit = fitted_exponent(pr, 10.0, 0.9 * t.L);
  EXPECT_NEAR(r_fit / r_theory, 1.0, 0.01) << r_fit;
  std::printf("closure A: r_fit = %.6f, r_theory = %.6f, t_steady = %g\n", r_fit, r_theory, r.t_steady);
  // The profiles themselves, and the deposit composition Phi = Gamma_s / sum Gamma of Eqs. 6-7.
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    if (pr.x[k] < 10.0) continue;
    const MixtureFractions m = mixture_fractions(pr.x[k], t.L, 0.15, 0.15, r_theory);
    // 0.01 absolute: above the scheme's O(dx/x) error at N = 400 (dx = 0.5), below the O(0.1) change of f.
    EXPECT_NEAR(pr.R_up[k] / pr.R[k], m.f_up, 0.01) << pr.x[k];
    EXPECT_NEAR(pr.phi_up[k], m.phi_up, 0.02) << pr.x[k];
  }
}

// Closure B (thin): f = 1/(1 + (Q_dn/Q_up) exp(gamma psi (L - x)/v)), exponential rather than power-law.
// The first-order scheme's O(dx) error in the decay length gives ~1% in f at N = 200; 3% allows that and
// fails for the power law of closure A (which differs by O(1) over the silo).
TEST(PdeMixture, ClosureBGivesExponentialProfile) {
  const TheoryParams t = mixture_silo(0.1);
  PdeParams d;
  d.N = 200;
  d.closure = Closure::B;
  d.rtol = 1e-8;
  d.steady_tol = 1e-8;
  const RunResult r = run(t, d);
  ASSERT_TRUE(r.steady);
  const PdeProfiles pr = profiles(r.problem, r.y);
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    if (pr.x[k] < 150.0) continue;  // further down f underflows toward 0: compare where it is O(1)
    const double f = 1.0 / (1.0 + std::exp(t.gamma * 0.15 * (t.L - pr.x[k]) / t.v0));
    EXPECT_NEAR(pr.R_up[k] / pr.R[k], f, 0.03) << pr.x[k];
  }
}

// Hard case 11: ahead of the toe nothing deposits, so the deposit composition Gamma_s / sum Gamma is 0/0;
// the profiles say NaN there instead of dividing round-off, and a finite composition in [0, 1] where the
// pile is forming.
TEST(PdeMixture, DepositCompositionIsUndefinedWhereNothingDeposits) {
  const TheoryParams t = mixture_silo(0.003);
  PdeParams d;
  d.N = 100;
  d.closure = Closure::A;
  d.R_c = 1e-4;
  RunOptions o;
  o.t_end = 60.0;  // the toe has rolled ~54 of the 200
  o.stop_when_steady = false;
  const RunResult r = run(t, d, o);
  const PdeProfiles pr = profiles(r.problem, r.y);
  int undefined = 0, defined = 0;
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    if (pr.x[k] < 100.0) {
      EXPECT_TRUE(std::isnan(pr.phi_up[k])) << pr.x[k];
      ++undefined;
    } else if (pr.x[k] > 190.0) {
      EXPECT_GE(pr.phi_up[k], 0.0) << pr.x[k];
      EXPECT_LE(pr.phi_up[k], 1.0) << pr.x[k];
      EXPECT_NEAR(pr.phi_up[k] + pr.phi_dn[k], 1.0, 1e-12);
      ++defined;
    }
  }
  EXPECT_GT(undefined, 0);
  EXPECT_GT(defined, 0);
}

}  // namespace
}  // namespace silofill::continuum::pde
