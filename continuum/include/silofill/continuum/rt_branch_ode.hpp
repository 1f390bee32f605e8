// An independent check of the branch that solve_log_equation picks: the differential form of
// rho + c ln rho = eta, d rho/d eta = rho/(rho + c), integrated with CVODE (BDF, dense Newton) in the log
// variables y = ln rho, tau = ln eta (dy/dtau = eta/(rho + c)) from the pouring wall (eta = 1, rho = 1)
// toward the far wall. The integral follows the branch through the boundary
// condition continuously, so where it and the algebraic root agree, the root is on the physical branch.
#pragma once

#include <vector>

namespace silofill::continuum {

struct BranchOdeOptions {
  double rtol = 1e-12;
  double atol = 1e-14;  // absolute tolerance on ln rho
};

// rho at each eta in `etas` (each in (0, 1], in any order); c > -1 (for c <= -1 the boundary value rho(1) = 1
// lies on the unphysical branch rho < -c, and std::invalid_argument is thrown). Throws SundialsError if CVODE
// fails (for example when the integration runs into the turning point, where d rho/d eta diverges).
std::vector<double> integrate_log_equation_branch(double c, const std::vector<double>& etas,
                                                  const BranchOdeOptions& options = {});

}  // namespace silofill::continuum
