// The closed-form (and implicit R_t) steady-state profiles of a scene's theory parameters on a uniform grid
// x_i in [x_min, L]: what `silofill theory` writes.
#pragma once

#include <vector>

#include "silofill/continuum/log_equation.hpp"
#include "silofill/continuum/theory_params.hpp"

namespace silofill::continuum {

struct TheoryProfiles {
  std::vector<double> x;
  std::vector<double> h;      // static height, h(L) = 0
  std::vector<double> theta;  // surface angle, radians
  std::vector<double> R;      // rolling layer (particles per column)
  std::vector<double> v;      // rolling velocity
  std::vector<RootStatus> status;
  double turning_point_x = 0.0;  // below it the R_t equation has no solution (0: none)

  // Mixtures only (empty otherwise).
  std::vector<double> R_up, R_dn, phi_up, phi_dn;
  double r = 0.0;  // exponent used (given, or gamma psi L/Q)
};

// Expects parameters that passed validation (check_theory_params). Throws GslError if the height
// quadrature fails.
TheoryProfiles compute_theory_profiles(const TheoryParams& p);

}  // namespace silofill::continuum
