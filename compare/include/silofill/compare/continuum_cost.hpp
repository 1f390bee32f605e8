// What the continuum half's accuracy costs in time, for the report (issue 7): the steady state the overlay
// solves (grid-sequenced Newton) on N0/8 ... 2 N0 cells (N0 the scene's continuum.N), each timed (median
// of `repeats`) and compared with the solution on 8 N0 cells where the lattice is compared: the profiles
// interpolated to x_j = 0.05 L + 1/3 + j < L, error = max(|R/R_ref - 1|, |theta - theta_ref|/theta_ref_scale)
// with theta_ref_scale the largest |theta_ref|. The scene's N0 is the chosen default. Grids the solver
// cannot do are left out (and named). Against a reference of 8 N0 the error of 2 N0 is underestimated by a
// quarter for a first-order error (a sixteenth for second order); 4 N0 would be by half, so it is not shown.
// Every solve of the study is given at most kCostStepBudget time steps of transient (or the scene's
// continuum.max_steps if smaller): a grid on which Newton fails and the transient oscillates instead of
// settling (physics.md §3 case 3) is then a note, not a run without end.
#pragma once

#include <string>
#include <vector>

#include "silofill/continuum/pde/pde_params.hpp"
#include "silofill/continuum/theory_params.hpp"

namespace silofill::compare {

inline constexpr long kCostStepBudget = 5000;

struct CostPoint {
  int N = 0;
  double seconds = 0;  // median wall time of one steady solve
  double error = 0;    // against the 8 N0 reference
  bool is_default = false;
};

struct ContinuumCost {
  std::vector<CostPoint> points;  // increasing N
  int reference_N = 0;
  std::vector<std::string> notes;  // grids that failed, and why
};

// Throws std::runtime_error when the reference grid cannot be solved.
ContinuumCost continuum_cost(const continuum::TheoryParams& theory, const continuum::pde::PdeParams& pde,
                             int repeats = 3);

}  // namespace silofill::compare
