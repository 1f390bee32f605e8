#include "silofill/compare/velocity_fit.hpp"

#include <cmath>
#include <stdexcept>

namespace silofill::compare {

VelocityFit fit_velocity(const std::vector<double>& x, const std::vector<double>& v,
                         const std::vector<double>& sigma_v, double x_lo, double x_hi) {
  VelocityFit out;
  out.fit = fit_inverse_law("fit_velocity", x, v, sigma_v, x_lo, x_hi, {"v0", "a"});
  out.v0 = out.fit.measurement(0);
  out.a = out.fit.measurement(1);
  out.covariance_v0_a = out.fit.covariance(0, 1);
  out.x_lo = x_lo;
  out.x_hi = x_hi;
  return out;
}

Measurement lambda_from_velocity(const VelocityFit& fit, Measurement gamma) {
  const double v0 = fit.v0.value, a = fit.a.value, g = gamma.value;
  if (!(v0 != 0.0)) throw std::invalid_argument("lambda_from_velocity: v0 = 0");
  if (!(gamma.error >= 0.0))
    throw std::invalid_argument("lambda_from_velocity: the error of gamma is negative");
  const double lambda = a * g / v0;
  // d lambda/d a = g/v0, d lambda/d v0 = -a g/v0^2, d lambda/d g = a/v0
  const double da = g / v0, dv = -a * g / (v0 * v0), dg = a / v0;
  const double var = da * da * fit.fit.covariance(1, 1) + dv * dv * fit.fit.covariance(0, 0) +
                     2.0 * da * dv * fit.fit.covariance(0, 1) + dg * dg * gamma.error * gamma.error;
  return {lambda, std::sqrt(var)};
}

}  // namespace silofill::compare
