#include "run_constancy.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace silofill::study {
namespace {

using nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

bool bootstrapped(const compare::MixtureStudy& m) {
  return m.constancy_r_boot.size() == m.constancy.segments.size();
}

double segment_error(const compare::MixtureStudy& m, std::size_t k) {
  return bootstrapped(m) ? m.constancy_r_boot[k] : m.constancy.segments[k].r.error;
}

}  // namespace

ordered_json constancy_json(const compare::MixtureStudy& m) {
  const compare::ExponentConstancy& c = m.constancy;
  ordered_json j;
  j["window"] = c.segments.empty() ? ordered_json(nullptr)
                                   : ordered_json::array({c.segments.front().x_lo, c.segments.back().x_hi});
  j["segments"] = ordered_json::array();
  for (std::size_t k = 0; k < c.segments.size(); ++k) {
    const compare::ExponentSegment& s = c.segments[k];
    j["segments"].push_back({{"x_lo", s.x_lo},
                             {"x_hi", s.x_hi},
                             {"x_mid", s.x_mid},
                             {"points", s.points},
                             {"r", number(s.r.value)},
                             {"r_err", number(std::isfinite(s.r.value) ? segment_error(m, k) : kNaN)}});
  }
  j["used"] = c.used;
  j["mean"] = number(c.ok() ? c.mean.value : kNaN);
  j["mean_err"] = number(c.ok() ? c.mean.error : kNaN);
  j["chi2"] = number(c.ok() ? c.chi2 : kNaN);
  j["dof"] = c.dof;
  j["p_value"] = number(c.ok() ? c.p_value : kNaN);
  j["spread"] = number(c.ok() ? c.spread : kNaN);
  j["relative_spread"] = number(c.ok() ? c.relative_spread : kNaN);
  j["relative_spread_err"] = number(c.ok() ? m.relative_spread_boot : kNaN);
  j["errors"] = bootstrapped(m) ? "r_err and relative_spread_err: bootstrap over members"
                                : "r_err: the segment fits' own; relative_spread_err: none without bootstrap";
  return j;
}

std::string constancy_text(const compare::MixtureStudy& m) {
  const compare::ExponentConstancy& c = m.constancy;
  if (!c.ok())
    return fmt::format("- r(x) constancy: only {} of {} segments have an exponent.\n", c.used,
                       c.segments.size());
  std::string row;
  for (std::size_t k = 0; k < c.segments.size(); ++k) {
    const compare::ExponentSegment& s = c.segments[k];
    row += fmt::format("{}[{:.0f}, {:.0f}]: {}", k ? "; " : "", s.x_lo, s.x_hi,
                       std::isfinite(s.r.value) ? fmt::format("{:.3f} ± {:.3f}", s.r.value, segment_error(m, k))
                                                : std::string("—"));
  }
  return fmt::format(
      "- r(x) constancy over x ∈ [{:.0f}, {:.0f}] in {} segments of equal width in ln x (docs/sweeps.md): "
      "{}. A constant r has χ² = {:.4g} for {} dof (p = {:.3g}); the exponents scatter by τ = {:.3g} beyond "
      "their errors, a relative spread τ/r̄ = {:.3f}{} (r̄ = {:.3f}).\n",
      c.segments.front().x_lo, c.segments.back().x_hi, c.segments.size(), row, c.chi2, c.dof, c.p_value,
      c.spread, c.relative_spread,
      std::isfinite(m.relative_spread_boot) ? fmt::format(" ± {:.3f}", m.relative_spread_boot) : "",
      c.mean.value);
}

}  // namespace silofill::study
