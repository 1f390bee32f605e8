// Names of the model choices and the constraints between theory parameters that no single key's
// range can express. The scene loader reports each ParamProblem at the named key's place in the file.
#include "silofill/continuum/theory_params.hpp"

#include <charconv>
#include <cmath>
#include <numbers>

namespace silofill::continuum {
namespace {

// Shortest text that reads back as x; <format> is not available in GCC 12, and continuum links no fmt.
std::string num(double x) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  if (ec != std::errc()) return "?";
  return std::string(buf, end);
}

}  // namespace

std::string_view to_string(RtForm f) {
  switch (f) {
    case RtForm::paper:
      return "paper";
    case RtForm::minus:
      return "minus";
    case RtForm::conservative:
      return "conservative";
  }
  return "?";
}

std::string_view to_string(FlowModel f) {
  switch (f) {
    case FlowModel::thin:
      return "thin";
    case FlowModel::thick:
      return "thick";
  }
  return "?";
}

std::string_view to_string(SlopeModel s) {
  switch (s) {
    case SlopeModel::linear:
      return "linear";
    case SlopeModel::tangent:
      return "tan";  // the scene files' spelling
  }
  return "?";
}

std::optional<RtForm> rt_form_from_string(std::string_view s) {
  for (auto f : {RtForm::paper, RtForm::minus, RtForm::conservative})
    if (to_string(f) == s) return f;
  return std::nullopt;
}

std::optional<FlowModel> flow_model_from_string(std::string_view s) {
  for (auto f : {FlowModel::thin, FlowModel::thick})
    if (to_string(f) == s) return f;
  return std::nullopt;
}

std::optional<SlopeModel> slope_model_from_string(std::string_view s) {
  for (auto m : {SlopeModel::linear, SlopeModel::tangent})
    if (to_string(m) == s) return m;
  return std::nullopt;
}

std::vector<ParamProblem> check_theory_params(const TheoryParams& p) {
  std::vector<ParamProblem> out;
  const bool thick = p.flow == FlowModel::thick;

  // A NaN theta_n means "not given" (the scene loader's convention); thin flow never reads it.
  if (thick && !std::isfinite(p.theta_n))
    out.push_back({"theory.theta_n", "missing: thick flow (flow = \"thick\") needs the neutral angle theta_n",
                   "theta_n or theta_n_deg in [theory], -pi/2 < theta_n < pi/2"});

  if (thick && p.lambda != 0)
    out.push_back({"theory.lambda",
                   "lambda = " + num(p.lambda) +
                       " with flow = \"thick\": the velocity correction is defined for "
                       "thin flow only",
                   "lambda = 0 with thick flow"});

  if (!(p.x_min < p.L))
    out.push_back(
        {"theory.x_min", "x_min = " + num(p.x_min) + " is not less than L = " + num(p.L), "x_min < silo.L"});

  if (p.mixture) {
    const MixtureParams& m = *p.mixture;
    if (!(m.theta_up > m.theta_dn))
      out.push_back({"mixture.theta_up",
                     "theta_up = " + num(m.theta_up) +
                         " rad is not greater than theta_dn = " + num(m.theta_dn) + " rad",
                     "theta_up > theta_dn: 'up' is the stickier species"});
    const double total = m.Q_up + m.Q_dn;
    if (!(std::abs(p.Q - total) <= 1e-12 * std::abs(total)))
      out.push_back({"silo.Q", "Q = " + num(p.Q) + " differs from Q_up + Q_dn = " + num(total),
                     "Q = Q_up + Q_dn to 1e-12 relative, or no Q with a [mixture]"});
  }

  // With tan(theta) = dh/dx the steepest angle of the closed form, reached at x_min, must stay above
  // -pi/2, or the height profile is undefined there. The conservative form shifts x by lambda/gamma.
  if (p.slope == SlopeModel::tangent && !thick) {
    const bool shifted = p.rt_form == RtForm::conservative && p.lambda != 0;
    const double angle = p.theta_rep - p.v0 / (p.gamma * p.x_min + (shifted ? p.lambda : 0.0));
    if (!(angle > -std::numbers::pi / 2)) {
      const double reach = p.v0 / (p.theta_rep + std::numbers::pi / 2);
      const std::string bound =
          shifted ? "x_min > (v0/(theta_rep + pi/2) - lambda)/gamma = " + num((reach - p.lambda) / p.gamma)
                  : "x_min > v0/(gamma (theta_rep + pi/2)) = " + num(reach / p.gamma);
      out.push_back({"theory.x_min",
                     "with slope = \"tan\" the angle at x_min, " +
                         std::string(shifted ? "theta_rep - v0/(gamma x_min + lambda)"
                                             : "theta_rep - v0/(gamma x_min)") +
                         " = " + num(angle) + " rad, is not above -pi/2",
                     bound});
    }
  }
  return out;
}

}  // namespace silofill::continuum
