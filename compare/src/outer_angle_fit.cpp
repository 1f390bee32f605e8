#include "silofill/compare/outer_angle_fit.hpp"

#include <cmath>
#include <stdexcept>

namespace silofill::compare {

OuterAngleFit fit_outer_angle(const std::vector<double>& x, const std::vector<double>& theta,
                              const std::vector<double>& sigma_theta, double x_lo, double x_hi) {
  OuterAngleFit out;
  out.fit = fit_inverse_law("fit_outer_angle", x, theta, sigma_theta, x_lo, x_hi, {"theta_rep", "c"});
  out.theta_rep = out.fit.measurement(0);
  out.c = out.fit.measurement(1);
  out.covariance_theta_c = out.fit.covariance(0, 1);
  out.x_lo = x_lo;
  out.x_hi = x_hi;
  return out;
}

Measurement gamma_from_outer_fit(const OuterAngleFit& fit, Measurement v) {
  const double c = fit.c.value;
  if (!(c != 0.0) || !std::isfinite(c))
    throw std::invalid_argument("gamma_from_outer_fit: c = v/gamma is zero");
  if (!(v.error >= 0.0)) throw std::invalid_argument("gamma_from_outer_fit: the error of v is negative");
  const double gamma = v.value / c;
  return {gamma, std::hypot(v.error / c, v.value * fit.c.error / (c * c))};
}

}  // namespace silofill::compare
