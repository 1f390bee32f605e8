// theta_rep and the exchange rate from the local exchange law of a steadily rising pile (physics.md §2.1,
// BCRE thin flow). A pile whose surface rises at the same rate everywhere takes up u = Q/L grains per
// column and step at every x, and the exchange Gamma = gamma R (theta_rep - theta) supplies them, so
//
//   theta(x) = theta_rep - K / R(x),   K = u / gamma,
//
// whatever R(x) is. Unlike theta_rep - c/x (outer_angle_fit.hpp) it does not assume R proportional to x, and
// its theta_rep is the angle at which the exchange vanishes: a material angle, where the slope over a window
// of a finite pile still carries the deficit K/R (large when gamma is small). Fitting theta against 1/R at
// two silo widths tests the law itself: a local medium gives the same theta_rep and gamma at both.
//
// Weighted least squares, linear in (theta_rep, K), on every stride-th point of the window (windowed angles
// that far apart share no column, so their errors are independent). The errors of R enter through the
// effective variance sigma_theta^2 + (K sigma_R / R^2)^2 with K from a first pass. Angles in radians.
#pragma once

#include <vector>

#include "silofill/compare/nonlinear_fit.hpp"

namespace silofill::compare {

struct ExchangeLawFit {
  FitResult fit;          // parameters "theta_rep" (radians) and "K" (radians x grains per column)
  Measurement theta_rep;  // radians
  Measurement K;
  Measurement gamma;  // u / K: grains exchanged per rolling grain, step and radian of deficit
  double x_lo = 0.0, x_hi = 0.0;
  bool errors_from_scatter = false;  // no errors were given (then chi2 is against unit weights)
  double chi2_per_dof() const { return fit.chi2_per_dof(); }
};

// u: the uptake per column and step (Q/L). sigma_theta and sigma_R both empty: unit weights, R exact, and
// the errors from the scatter about the law (covariance scaled by chi2/dof). Throws std::invalid_argument
// (naming the column) for mismatched lengths, non-finite data, sigma_theta <= 0, R <= 0 or sigma_R < 0 in the
// window, u <= 0, stride < 1, or fewer than 3 thinned points.
ExchangeLawFit fit_exchange_law(const std::vector<double>& x, const std::vector<double>& theta,
                                const std::vector<double>& sigma_theta, const std::vector<double>& R,
                                const std::vector<double>& sigma_R, double u, double x_lo, double x_hi,
                                int stride);

}  // namespace silofill::compare
