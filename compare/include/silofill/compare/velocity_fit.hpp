// The rolling velocity profile v(x) = v0 - a/x (physics.md §1.5; the paper finds v0 = 0.90 +- 0.01,
// a = 1.6 +- 0.2), fitted over a window [x_lo, x_hi] with weights 1/sigma_v^2. Linear in (v0, a): solved
// exactly (fit_linear_model), unscaled errors (sigma_v taken as the true standard errors).
#pragma once

#include <vector>

#include "silofill/compare/nonlinear_fit.hpp"

namespace silofill::compare {

struct VelocityFit {
  FitResult fit;  // parameters "v0" (lattice constants per step) and "a" (lattice constants^2 per step)
  Measurement v0;
  Measurement a;
  double covariance_v0_a = 0.0;
  double x_lo = 0.0, x_hi = 0.0;
  double chi2_per_dof() const { return fit.chi2_per_dof(); }
};

// Throws std::invalid_argument like fit_outer_angle.
VelocityFit fit_velocity(const std::vector<double>& x, const std::vector<double>& v,
                         const std::vector<double>& sigma_v, double x_lo, double x_hi);

// lambda = a gamma / v0, from a = lambda v0/gamma (the v(theta) velocity correction with the thin-flow
// angle theta - theta_rep = -v0/(gamma x)). First-order error with the fit's covariance of (v0, a) and an
// independent gamma.
Measurement lambda_from_velocity(const VelocityFit& fit, Measurement gamma);

}  // namespace silofill::compare
