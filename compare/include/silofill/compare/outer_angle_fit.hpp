// theta_rep and gamma from the slope angle of the outer region (physics.md §2.1, paper Eq. 1):
//
//   theta(x) = theta_rep - c/x,   c = v/gamma   (thin flow, constant rolling velocity v)
//
// fitted over a given window [x_lo, x_hi] with weights 1/sigma_theta^2. The model is linear in
// (theta_rep, c), so the weighted least-squares solution is exact (fit_linear_model); the errors are the
// unscaled ones, (X^T W X)^-1, i.e. they assume sigma_theta are the true standard errors (the fit also
// carries the chi2/dof-scaled covariance). Angles in radians.
#pragma once

#include <string>
#include <vector>

#include "silofill/compare/nonlinear_fit.hpp"

namespace silofill::compare {

struct OuterAngleFit {
  FitResult fit;  // parameters "theta_rep" (radians) and "c" (lattice constants x radians)
  Measurement theta_rep;
  Measurement c;
  double covariance_theta_c = 0.0;
  double x_lo = 0.0, x_hi = 0.0;  // the window
  double chi2_per_dof() const { return fit.chi2_per_dof(); }
};

// Throws std::invalid_argument (via profile_window) for mismatched lengths, non-finite data in the window,
// sigma <= 0, x <= 0 in the window, or fewer than 2 points in it.
OuterAngleFit fit_outer_angle(const std::vector<double>& x, const std::vector<double>& theta,
                              const std::vector<double>& sigma_theta, double x_lo, double x_hi);

// The outer region by a stated rule, not by hand: within the search window [x_lo, x_hi] (the lattice's
// [0.5 L, 0.9 L)), the lowest start x0 such that theta_rep - c/x fits theta on [x0, x_hi] with a chi2
// p-value >= p_min. The test uses every stride-th point only (stride = the slope window: windowed angles
// that far apart share no column, so their errors are independent); the fit itself then uses every point of
// [x0, x_hi]. At least min_independent thinned points (2 degrees of freedom). When no start passes, found =
// false and the region is the start with the largest p-value (reason says so): on the lattice the upper
// half of the pile often holds the end of the flattened inner region, where theta(x) rises steeply.
struct OuterRegionCriterion {
  int stride = 5;
  double p_min = 0.01;
  int min_independent = 4;
};

struct OuterRegion {
  bool found = false;
  double x_lo = 0.0, x_hi = 0.0;  // the chosen region
  double p_value = 0.0;           // of the thinned test at the chosen start
  int tested = 0;                 // thinned points in that test
  std::string reason;
};

// Throws std::invalid_argument (via profile_window) when the search window holds fewer than
// (min_independent - 1) stride + 1 usable points, or for stride < 1, min_independent < 3.
OuterRegion outer_region(const std::vector<double>& x, const std::vector<double>& theta,
                         const std::vector<double>& sigma_theta, double x_lo, double x_hi,
                         const OuterRegionCriterion& criterion = {});

// gamma = v/c with v the rolling velocity (measured independently of the angle profile, so v and c are
// uncorrelated): sigma_gamma^2 = (sigma_v/c)^2 + (v sigma_c/c^2)^2 (first order). Throws
// std::invalid_argument for c = 0 or a negative error.
Measurement gamma_from_outer_fit(const OuterAngleFit& fit, Measurement v);

}  // namespace silofill::compare
