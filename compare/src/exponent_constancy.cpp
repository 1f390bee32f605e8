#include "silofill/compare/exponent_constancy.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "silofill/compare/linear_fit.hpp"

namespace silofill::compare {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

Heterogeneity heterogeneity(const std::vector<double>& v, const std::vector<double>& s) {
  if (v.size() != s.size() || v.size() < 2)
    throw std::invalid_argument("heterogeneity: needs at least two values, each with an error");
  double s1 = 0, s2 = 0, swv = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!(std::isfinite(v[k]) && std::isfinite(s[k]) && s[k] > 0))
      throw std::invalid_argument("heterogeneity: values must be finite with errors > 0");
    const double w = 1 / (s[k] * s[k]);
    s1 += w;
    s2 += w * w;
    swv += w * v[k];
  }
  Heterogeneity h;
  h.mean = {swv / s1, 1 / std::sqrt(s1)};
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double d = v[k] - h.mean.value;
    h.chi2 += d * d / (s[k] * s[k]);
  }
  h.dof = static_cast<int>(v.size()) - 1;
  h.tau = std::sqrt(std::max(0.0, (h.chi2 - h.dof) / (s1 - s2 / s1)));
  return h;
}

ExponentConstancy exponent_constancy(const LocalExponent& local, double L, const ConstancyOptions& o) {
  if (!(L > 0)) throw std::invalid_argument("exponent_constancy: L must be positive");
  if (!(o.lo > 0 && o.lo < o.hi && o.hi <= 1))
    throw std::invalid_argument("exponent_constancy: the window must satisfy 0 < lo < hi <= 1");
  if (o.segments < 2 || o.min_points < 3)
    throw std::invalid_argument("exponent_constancy: needs segments >= 2 and min_points >= 3");
  const std::size_t n = local.x.size();
  if (local.logit.size() != n || local.logit_err.size() != n || local.resolved.size() != n)
    throw std::invalid_argument("exponent_constancy: a logit profile of mismatched length");

  ExponentConstancy c;
  const double ratio = o.hi / o.lo;
  std::vector<double> v, s;
  for (int k = 0; k < o.segments; ++k) {
    ExponentSegment seg;
    seg.x_lo = o.lo * L * std::pow(ratio, static_cast<double>(k) / o.segments);
    seg.x_hi = o.lo * L * std::pow(ratio, static_cast<double>(k + 1) / o.segments);
    seg.x_mid = std::sqrt(seg.x_lo * seg.x_hi);
    const bool last = k + 1 == o.segments;
    std::vector<double> u, y, e;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = local.x[i];
      if (x < seg.x_lo || (last ? x > seg.x_hi : x >= seg.x_hi)) continue;
      if (!local.resolved[i] || !std::isfinite(local.logit[i]) || !(local.logit_err[i] > 0)) continue;
      u.push_back(std::log(x / L));
      y.push_back(local.logit[i]);
      e.push_back(local.logit_err[i]);
    }
    seg.points = static_cast<int>(u.size());
    seg.r = {kNaN, kNaN};
    if (seg.points >= o.min_points) {
      const LinearFit f = fit_line(u, y, e);
      seg.r = {f.parameters(1), f.error(1)};
      v.push_back(seg.r.value);
      s.push_back(seg.r.error);
    }
    c.segments.push_back(seg);
  }
  c.used = static_cast<int>(v.size());
  if (!c.ok()) {
    c.mean = {kNaN, kNaN};
    c.chi2 = c.p_value = c.spread = c.relative_spread = kNaN;
    return c;
  }
  const Heterogeneity h = heterogeneity(v, s);
  c.mean = h.mean;
  c.chi2 = h.chi2;
  c.dof = h.dof;
  c.p_value = gsl_cdf_chisq_Q(h.chi2, h.dof);
  c.spread = h.tau;
  c.relative_spread = h.tau / std::abs(h.mean.value);
  return c;
}

}  // namespace silofill::compare
