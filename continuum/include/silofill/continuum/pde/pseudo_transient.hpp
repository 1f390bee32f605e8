// Pseudo-transient continuation (Kelley and Keyes, SIAM J. Numer. Anal. 35, 508, 1998): the start of the
// Newton steady solve (steady.hpp) on its coarsest grid, and its fallback on a finer grid where Newton fails.
// Implicit Euler steps of the co-moving equations dy/dtau = f(y), one Newton iteration per step,
//   (I - dtau_k J(y_k)) delta = dtau_k f(y_k),   y_{k+1} = y_k + delta  (R clipped at 0).
// The step size follows the residual as in the switched evolution relaxation (Mulder and van Leer, 1985),
// dtau_{k+1} = dtau_k ||f_k|| / ||f_{k+1}||, but grows at least twofold (at most tenfold) when the residual
// falls, so that it does not crawl while the residual falls slowly (a slow exchange, gamma = 0.003), and it
// never falls below the first step L/(N v0). A step whose residual is not finite or more than doubles is
// taken again at a quarter of dtau. As f -> 0 the steps become Newton's. tau is not time: the path is not the
// filling, only its end point is the steady state. ||.|| is the root mean square of f in units of Q/L,
// weighted by the cell widths (the front's advance lowers it; the steady criterion's max norm stays at 1
// until the front reaches the far wall); the target is met in the steady criterion's norm, max(rise, roll
// residual).
#pragma once

#include <string>
#include <vector>

#include "silofill/continuum/pde/rhs.hpp"

namespace silofill::continuum::pde {

struct PseudoTransientOutcome {
  bool reached = false;  // the residual reached the target
  long steps = 0;        // accepted steps
  long rejected = 0;     // steps taken again at a smaller dtau
  double residual = 0;   // at the end
  std::string failure;   // why it stopped short (empty when reached)
};

// From y (updated in place, also when it fails) until the residual is <= target, within max_steps steps.
PseudoTransientOutcome pseudo_transient(const System& system, std::vector<double>& y, double target,
                                        long max_steps);

}  // namespace silofill::continuum::pde
