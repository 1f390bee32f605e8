#include "silofill/compare/outer_angle_fit.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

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

OuterRegion outer_region(const std::vector<double>& x, const std::vector<double>& theta,
                         const std::vector<double>& sigma_theta, double x_lo, double x_hi,
                         const OuterRegionCriterion& c) {
  if (c.stride < 1 || c.min_independent < 3 || !(c.p_min >= 0.0 && c.p_min < 1.0))
    throw std::invalid_argument("outer_region: stride >= 1, min_independent >= 3 and p_min in [0, 1)");
  const int span = (c.min_independent - 1) * c.stride + 1;  // fewest points of a candidate region
  const std::vector<int> idx = profile_window("outer_region", x, theta, sigma_theta, x_lo, x_hi, span, true);
  const int n = static_cast<int>(idx.size());
  OuterRegion best;
  best.p_value = -1.0;
  for (int s = 0; s + span <= n; ++s) {
    std::vector<double> tx, ty, ts;
    for (int k = s; k < n; k += c.stride) {
      const auto i = static_cast<std::size_t>(idx[static_cast<std::size_t>(k)]);
      tx.push_back(x[i]);
      ty.push_back(theta[i]);
      ts.push_back(sigma_theta[i]);
    }
    const double inf = std::numeric_limits<double>::infinity();
    const FitResult f = fit_inverse_law("outer_region", tx, ty, ts, -inf, inf, {"theta_rep", "c"});
    const double p = f.p_value();
    const double start = x[static_cast<std::size_t>(idx[static_cast<std::size_t>(s)])];
    if (p >= c.p_min) {
      OuterRegion r;
      r.found = true;
      r.x_lo = start;
      r.x_hi = x[static_cast<std::size_t>(idx.back())];
      r.p_value = p;
      r.tested = f.points;
      r.reason = fmt::format(
          "lowest start in [{:.4g}, {:.4g}] where theta_rep - c/x fits {} with p = {:.3g} >= {:.3g} ({} "
          "points tested)",
          x_lo, x_hi, c.stride == 1 ? std::string("every point") : fmt::format("every {}th point", c.stride),
          p, c.p_min, f.points);
      return r;
    }
    if (p > best.p_value) {
      best.x_lo = start;
      best.p_value = p;
      best.tested = f.points;
    }
  }
  best.x_hi = x[static_cast<std::size_t>(idx.back())];
  best.reason = fmt::format(
      "theta_rep - c/x fits no region [x0, {:.4g}] with x0 >= {:.4g} at p >= {:.3g}; the start with the "
      "largest p-value ({:.3g}, x0 = {:.4g}) is used",
      best.x_hi, x_lo, c.p_min, best.p_value, best.x_lo);
  return best;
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
