#include "run_headlines.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "silofill/study/support.hpp"  // degrees

namespace silofill::study {

using compare::Measurement;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

std::vector<Headline> headlines(const compare::Study& st) {
  const compare::OneSpeciesStudy& o = st.one;
  std::vector<Headline> h;
  h.push_back({"theta_rep_deg", "degrees",
               o.outer.fit.points
                   ? Measurement{degrees(o.outer.theta_rep.value), degrees(o.outer.theta_rep.error)}
                   : Measurement{kNaN, kNaN}});
  h.push_back({"gamma", "per radian per step", o.gamma.value > 0 ? o.gamma : Measurement{kNaN, kNaN}});
  h.push_back(
      {"v0", "lattice constants per step", o.velocity.fit.points ? o.velocity.v0 : Measurement{kNaN, kNaN}});
  h.push_back(
      {"a", "lattice constants^2 per step", o.velocity.fit.points ? o.velocity.a : Measurement{kNaN, kNaN}});
  const char* forms[] = {"lambda_paper", "lambda_minus", "lambda_conservative"};
  for (std::size_t f = 0; f < 3; ++f)
    h.push_back({forms[f], "lattice constants per step per radian",
                 f < o.rt.size() && o.rt[f].usable() ? o.rt[f].lambda : Measurement{kNaN, kNaN}});
  h.push_back({"r", "dimensionless", st.mix.ok ? st.mix.exponent.r : Measurement{kNaN, kNaN}});
  for (std::size_t i = 0; i < h.size() && i < st.bootstrap.estimates.size(); ++i) {
    double se = st.bootstrap.estimates[i].standard_error;
    if (i == 0) se = degrees(se);
    // A value without an error of its own (lambda pinned at its bound) gets no bootstrap error either.
    h[i].bootstrap_se = std::isfinite(h[i].fit.error) ? se : kNaN;
    h[i].bootstrap_undefined = st.bootstrap.estimates[i].undefined;
  }
  return h;
}

void add_outer_slope_headlines(std::vector<Headline>& heads, const lattice::EnsembleProfiles& ensemble) {
  const Measurement slope{ensemble.theta_rep, ensemble.theta_rep_err};
  heads.push_back({"theta_outer_slope_deg", "degrees", {degrees(slope.value), degrees(slope.error)}});
  const Headline& v0 = heads[2];
  const double c = std::cos(slope.value), t = std::tan(slope.value);
  const Measurement v = v0.best();
  heads.push_back({"v0_along_slope",
                   "lattice constants per step",
                   {v.value / c, std::hypot(v.error / c, v.value * t / c * slope.error)}});
}

const Headline& headline_named(const std::vector<Headline>& heads, std::string_view name) {
  for (const Headline& h : heads)
    if (h.name == name) return h;
  throw std::logic_error(std::string(name));
}

const std::vector<std::string>& target_quantities() {
  static const std::vector<std::string> q{
      "theta_rep_deg", "gamma", "v0", "a", "lambda_paper", "lambda_minus", "lambda_conservative", "r"};
  return q;
}

std::string fmt_value(double v, double e) {
  if (!std::isfinite(v)) return "—";
  if (!std::isfinite(e)) return fmt::format("{:.4g}", v);
  return fmt::format("{:.4g} ± {:.2g}", v, e);
}

}  // namespace silofill::study
