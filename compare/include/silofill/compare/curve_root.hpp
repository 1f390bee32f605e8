// Solving a measured curve for the abscissa that gives a target value: y(x) known at points x_i with standard
// errors e_i (a calibration curve theta(mu) measured by ensembles), find x* with y(x*) = target. The curve
// between the points is the monotone cubic (Steffen) interpolant, which passes through every point and adds
// no wiggles; x* is found by Brent's method inside the first interval whose end values bracket the target.
// The error of x* comes from the curve's and the target's: dx = sqrt(e(x*)^2 + e_target^2) / |y'(x*)|, with
// e(x) interpolated linearly between the points' errors.
#pragma once

#include <string>
#include <vector>

namespace silofill::compare {

struct CurveRoot {
  bool found = false;
  double x = 0.0, x_err = 0.0;  // the root and its standard error
  double slope = 0.0;           // dy/dx at the root
  std::string why;              // when not found: why (no bracket, too few points)
};

// Points need not be sorted; x values must be distinct. At least 2 points.
CurveRoot curve_root(std::vector<double> x, std::vector<double> y, std::vector<double> y_err, double target,
                     double target_err = 0.0);

// The curve's value (and its interpolated error) at x, inside the measured range; NaN outside.
struct CurveValue {
  double y = 0.0, err = 0.0;
};
CurveValue curve_value(std::vector<double> x, std::vector<double> y, std::vector<double> y_err, double at);

}  // namespace silofill::compare
