// How does a quantity depend on a swept parameter? (issue 9: does r grow in proportion to psi, does it
// depend on Q_dn/Q_up?) Three weighted fits of y against x and Akaike's choice among them
// (model_selection.hpp):
//
//   constant:      y = c          (y does not depend on x)
//   proportional:  y = b x        (y grows in proportion to x: closure A's r = gamma psi L/Q for psi)
//   line:          y = a + b x    (a != 0: proportionality fails with an offset)
//
// each with its chi2 p-value (the fit's own test, against the errors given). Linear least squares, unscaled
// errors. Points with a non-finite x, y or sigma, or sigma <= 0, are left out.
#pragma once

#include <vector>

#include "silofill/compare/model_selection.hpp"
#include "silofill/compare/nonlinear_fit.hpp"

namespace silofill::compare {

struct TrendFits {
  FitResult constant;      // parameter "c"
  FitResult proportional;  // parameter "b"
  FitResult line;          // parameters "a", "b"
  ModelTable table;        // in that order
  int points = 0;
  static double p_value(const FitResult& f);  // of chi2 with f.dof; NaN for dof = 0
};

// Throws std::invalid_argument for mismatched lengths or fewer than 3 usable points.
TrendFits fit_trend(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma);

}  // namespace silofill::compare
