// The static height h(x) from an angle profile theta(x), h(L) = 0 at the pouring wall:
//   linear slope:   dh/dx = theta          (small-slope theory)
//   tangent slope:  dh/dx = tan(theta)     (the paper's definition of the measured slope)
// integrated piecewise between the grid points with GSL's CQUAD (adaptive, robust near the 1/x rise of
// theta at the far wall) and accumulated from the pouring wall downward.
#pragma once

#include <functional>
#include <stdexcept>
#include <vector>

#include "silofill/continuum/theory_params.hpp"

namespace silofill::continuum {

class GslError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// xs ascending in (0, L]; theta must be finite on [xs.front(), L] (and > -pi/2 for the tangent slope).
// Entries of xs below `x_defined` get NaN (no profile there, e.g. below a turning point).
std::vector<double> height_from_angle(const std::function<double(double)>& theta,
                                      const std::vector<double>& xs, double L, SlopeModel slope,
                                      double x_defined = 0.0);

// Closed form for thin flow with constant v and the linear slope: h = (v/gamma) ln(L/x) - theta_rep (L - x).
double thin_flow_height_linear(double x, double L, double theta_rep, double v, double gamma);

}  // namespace silofill::continuum
