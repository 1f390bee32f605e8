// The reduced velocity-corrected steady state: find rho > 0 with
//
//     rho + c ln rho = eta,       c = s kappa,  kappa = lambda / (L gamma),  eta = x / L,  rho = R v0 / Q,
//
// s = +1 for the paper's Eq. 3 and s = -1 for the non-conservative form (docs/conventions.md).
//
// c > 0: the left side increases monotonically from -inf to +inf, so there is exactly one root,
//        rho = c omega(eta/c - ln c) with omega the Wright omega function.
// c < 0: with k = -c the left side rho - k ln rho has its minimum eta* = k (1 - ln k) at rho = k, where
//        the rolling speed v = v0 (1 - k/rho) vanishes. The physical branch is rho >= k (the one that
//        tends to rho = eta as k -> 0); it exists only for eta >= eta*. Below eta* there is no solution
//        and none is invented. On the branch, rho = k (1 + u) with u - log1p(u) = (eta - eta*)/k; that
//        difference is formed in quadruple precision near the turning point, where it cancels.
// c = 0: rho = eta.
#pragma once

namespace silofill::continuum {

enum class RootStatus { ok, no_solution };

struct Root {
  double value = 0.0;  // the root; NaN when status is no_solution
  RootStatus status = RootStatus::ok;
};

// Relative error <= 1e-13 (measured against a 50-digit reference, tests/continuum/log_equation_test.cpp)
// for |c| in [1e-12, 1e3] and eta in [1e-300, 1]; finite c and eta > 0 required (NaN otherwise).
Root solve_log_equation(double c, double eta);

// The turning point eta* = k (1 - ln k) of the c < 0 branch (k = -c); -inf for c >= 0 (no turning point).
double log_equation_turning_point(double c);

}  // namespace silofill::continuum
