// The steady state directly: Newton (KINSOL, line search, the exact banded Jacobian) on the discrete
// steady equations f(y) = 0 of the co-moving frame, with grid sequencing. On the coarsest grid (N/2^k
// cells, at least kMinSequencingCells) pseudo-transient continuation (pseudo_transient.hpp) starts from the
// flux-balanced state (R_s = Q_s x/(v0 L) on a pile at the feed's mean angle of repose) and brings the
// residual to 1e-2 of Q/L, so that Newton starts inside its basin; where it stalls, the scene's transient
// from an empty silo does the same. Each finer grid starts from the coarser solution interpolated onto it. f(y) = 0 determines h only up to a constant (only slopes enter the exchange, and
// the rows sum to zero, sum_i dx_i f_i = 0, for the conservative forms): the h row of the wall cell is
// replaced by h_0 = its starting value, and the constant is restored afterwards from the mass balance
// sum_i (y_h + y_R) dx_i = 0 of a run started from an empty silo. The steady state is still detected, not
// assumed: the result is steady only when the full right-hand side meets the same criterion as a run,
// max |dh/dt - Q/L| and max |dR/dt| <= steady_tol Q/L.
//
// A level where Newton fails (line search stalls, iteration limit, a singular Jacobian) is finished from the
// interpolated state by the pseudo-transient, and where that stalls too by the time integration; a coarsest
// grid where both starts fail hands the start to the next finer grid. The scene's step budget caps every
// pseudo-transient too (at most 500 steps). The level records say which happened. Only the conservative forms have a
// co-moving fixed point (the non-conservative form loses mass, so the rise is not Q/L): those scenes get
// std::invalid_argument naming continuum.method.
#pragma once

#include <string>
#include <vector>

#include "silofill/continuum/pde/run.hpp"

namespace silofill::continuum::pde {

inline constexpr int kMinSequencingCells = 25;

struct SteadyLevel {
  int N = 0;
  std::string how;        // "pseudo-transient" or "transient (pseudo-transient stalled: ...)" (the start),
                          // "newton", "pseudo-transient-fallback (KINSOL's flag)", "transient-fallback (...)",
                          // or "pseudo-transient stalled (...), transient failed, start handed to the next
                          // grid (...)"
  long newton_iters = 0;  // KINSOL nonlinear iterations on this level
  long steps = 0;         // pseudo-transient or time steps on this level
  double residual = 0;    // max(rise, roll residual) at the end of the level
  double seconds = 0;
};

struct SteadyResult {
  RunResult run;  // problem, y, steady, stats (summed over the levels), samples of the coarse transient
  std::vector<SteadyLevel> levels;
  double conservation_rel_err = 0;  // |sum_i dx_i f_i(y)| / Q: the discrete mass balance in rate form
};

SteadyResult solve_steady(const TheoryParams& theory, const PdeParams& params);

// y of one grid carried onto another: h and every R linearly interpolated between cell centres, and
// extrapolated from the outermost two beyond the first and last centre (R clipped at 0). Holding the value
// there instead halves the slope between the finer grid's first two cells, and with lambda > 0 that stops
// the rolling layer at the wall face: v = v0 + lambda (theta - theta_rep) <= 0, a singular Jacobian.
std::vector<double> interpolate_state(const Problem& from, const std::vector<double>& y, const Problem& to);

}  // namespace silofill::continuum::pde
