// How linear is R(x)? (physics.md §2.1: R = Q x/(v L) for constant v; paper Eq. 2, "R proportional to x with
// reasonable precision".) Two weighted fits over a window [x_lo, x_hi]:
//
//   line:          R = b x + c     (c != 0 is the deviation from proportionality; the conservative velocity
//                                   correction predicts c/b = lambda/gamma)
//   proportional:  R = b x
//
// each with its deviation profile: residual R_i - m_i, standardized residual (pull) (R_i - m_i)/sigma_i,
// relative deviation (R_i - m_i)/m_i with error sigma_i/|m_i|, and the largest |pull| and where it is.
// Both models are linear in their parameters: exact least squares, unscaled errors.
#pragma once

#include <vector>

#include "silofill/compare/nonlinear_fit.hpp"

namespace silofill::compare {

struct DeviationProfile {
  std::vector<double> x, model, residual, pull, relative, relative_err;
  double max_abs_pull = 0.0;  // max_i |R_i - m_i| / sigma_i
  double max_abs_pull_x = 0.0;
};

struct LinearityFit {
  FitResult line;          // parameters "b", "c"
  FitResult proportional;  // parameter "b"
  DeviationProfile line_deviation, proportional_deviation;
  Measurement offset;  // c/b (lattice constants), first-order error with cov(b, c)
  double intercept_pull() const { return line.parameters(1) / line.error(1); }  // c / sigma_c
};

// Throws std::invalid_argument for bad data in the window (profile_window) or fewer than 2 points.
LinearityFit fit_linearity(const std::vector<double>& x, const std::vector<double>& R,
                           const std::vector<double>& sigma_R, double x_lo, double x_hi);

}  // namespace silofill::compare
