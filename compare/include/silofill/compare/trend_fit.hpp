// How does a quantity depend on a swept parameter? (issue 9: does r grow in proportion to psi, does it
// depend on Q_dn/Q_up?) Three weighted fits of y against x and Akaike's choice among them
// (model_selection.hpp):
//
//   constant:      y = c          (y does not depend on x)
//   proportional:  y = b x        (y grows in proportion to x: closure A's r = gamma psi L/Q for psi)
//   line:          y = a + b x    (a != 0: proportionality fails with an offset)
//   power law:     y = c x^alpha  (alpha = 1: proportional; only where every x > 0 and y > 0 at the start)
//
// each with its chi2 p-value (FitResult::p_value, against the errors given), unscaled errors. The first
// three are linear least squares; the power law is a nonlinear fit (GSL) started from the weighted straight
// line of ln y against ln x. Points with a non-finite x, y or sigma, or sigma <= 0, are left out.
#pragma once

#include <vector>

#include "silofill/compare/model_selection.hpp"
#include "silofill/compare/nonlinear_fit.hpp"

namespace silofill::compare {

struct TrendFits {
  FitResult constant;      // parameter "c"
  FitResult proportional;  // parameter "b"
  FitResult line;          // parameters "a", "b"
  FitResult power;         // parameters "c", "alpha"; points = 0 when not fitted
  bool power_fitted = false;
  ModelTable table;  // in that order (the power law invalid when not fitted)
  int points = 0;
};

// Throws std::invalid_argument for mismatched lengths or fewer than 3 usable points.
TrendFits fit_trend(const std::vector<double>& x, const std::vector<double>& y,
                    const std::vector<double>& sigma);

}  // namespace silofill::compare
