// Solver for rho + c ln rho = eta (see the header for the branches).
//
// c > 0 goes through the Wright omega function. c < 0 is written as u - log1p(u) = d with rho = k (1 + u),
// d = (eta - eta*)/k = eta/k - 1 + ln k. In (u, d) the problem is well conditioned (relative condition
// number 1/2 at the turning point), so all the difficulty sits in forming d: it cancels when eta is close
// to eta*, and there it is formed in __float128 (113-bit significand).
#include "silofill/continuum/log_equation.hpp"

#include <quadmath.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "silofill/continuum/wright_omega.hpp"

namespace silofill::continuum {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = std::numeric_limits<double>::epsilon();

// g(u) = u - log1p(u) >= 0 for u >= 0, without the cancellation of the direct difference for small u:
// with y = u/(2+u), log1p(u) = 2 atanh(y) and u - log1p(u) = 2y^2/(1-y) - 2 (y^3/3 + y^5/5 + ...).
double u_minus_log1p(double u) {
  if (u > 1.0) return u - std::log1p(u);
  const double y = u / (2.0 + u);  // y <= 1/3
  const double y2 = y * y;
  double term = y * y2;  // y^(2n+1)
  double tail = 0.0;
  for (int n = 1; n < 40; ++n) {
    const double add = term / (2 * n + 1);
    tail += add;
    if (add <= tail * 1e-17) break;
    term *= y2;
  }
  return 2.0 * y2 / (1.0 - y) - 2.0 * tail;
}

// d = eta/k - 1 + ln k, correctly formed even when the three terms nearly cancel.
double turning_distance(double k, double eta) {
  const double a = eta / k;
  const double b = std::log(k) - 1.0;
  const double d = a + b;
  // Rounding in a, b and the sum is at most a few ulp of max(|a|, |b|, 1); recompute when that is not
  // negligible against d (the threshold leaves a factor of 1e3 of margin for the 1e-13 target).
  const double scale = std::max({std::abs(a), std::abs(b), 1.0});
  if (std::abs(d) > 1e-2 * scale) return d;
  const __float128 q =
      static_cast<__float128>(eta) / static_cast<__float128>(k) + logq(static_cast<__float128>(k)) - 1;
  return static_cast<double>(q);
}

// Solves u - log1p(u) = d for u >= 0 by Newton's method from an asymptotic start.
double solve_u(double d) {
  if (d == 0.0) return 0.0;
  double u;
  if (d < 1.5) {
    const double p = std::sqrt(2.0 * d);  // inversion of u^2/2 - u^3/3 + ... about the branch point
    u = p * (1.0 + p * (1.0 / 3.0 + p * (1.0 / 36.0 + p * (-1.0 / 270.0))));
  } else {
    const double s = d + 1.0;  // w - ln w = s with w = 1 + u; w ~ s + ln s
    const double l = std::log(s);
    u = s + l + l / s - 1.0;
  }
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double g = u_minus_log1p(u) - d;
    const double step = g * (1.0 + u) / u;  // g / g'(u), g'(u) = u/(1+u)
    double next = u - step;
    if (next <= 0.0) next = 0.5 * u;  // stay on the branch u > 0
    const bool done = std::abs(next - u) <= 2.0 * kEps * next;
    u = next;
    if (done) break;
  }
  return u;
}

}  // namespace

double log_equation_turning_point(double c) {
  if (!(c < 0.0)) return -std::numeric_limits<double>::infinity();
  const double k = -c;
  return k * (1.0 - std::log(k));
}

Root solve_log_equation(double c, double eta) {
  if (!std::isfinite(c) || !std::isfinite(eta) || !(eta > 0.0)) return {kNaN, RootStatus::no_solution};
  if (c == 0.0) return {eta, RootStatus::ok};

  if (c > 0.0) {
    // rho = c w with w + ln w = eta/c - ln c. ln rho = eta/c - w gives rho without forming c w when that
    // product would leave the double range.
    const double w = wright_omega(eta / c - std::log(c));
    double rho = c * w;
    if (!(rho > 0.0) || !std::isfinite(rho)) rho = std::exp(eta / c - w);
    return {rho, RootStatus::ok};
  }

  const double k = -c;
  const double d = turning_distance(k, eta);
  if (d < 0.0) return {kNaN, RootStatus::no_solution};
  const double u = solve_u(d);
  return {k * (1.0 + u), RootStatus::ok};
}

}  // namespace silofill::continuum
