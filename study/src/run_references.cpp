#include "run_references.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <string_view>

#include "silofill/study/run.hpp"  // paper_values_text

namespace silofill::study {

using compare::Measurement;
using scene::Scene;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

std::vector<Reference> paper_references(const Scene& scene) {
  std::vector<Reference> refs;
  const toml::table t =
      toml::parse(paper_values_text(), std::string_view("data/reference/paper-values.toml"));
  auto num = [&](std::string_view path) { return t.at_path(path).value_or(kNaN); };
  refs.push_back({"v0", num("mixture.velocity_v0"), num("mixture.velocity_v0_err"), "v_a(x) ~ v0 - a/x"});
  refs.push_back({"a", num("mixture.velocity_a"), num("mixture.velocity_a_err"), "v_a(x) ~ v0 - a/x"});
  refs.push_back({"v0_along_slope", num("mixture.velocity_v0"), num("mixture.velocity_v0_err"),
                  "v0 = 0.9, if the paper's v is along the surface: v0/cos(outer slope)"});
  if (scene.is_mixture()) {
    const double psi = scene.theory.mixture->theta_up - scene.theory.mixture->theta_dn;
    const double psi_a = num("mixture.psi_A"), psi_b = num("mixture.psi_B");
    const bool a = std::abs(psi - psi_a) < std::abs(psi - psi_b);
    refs.push_back({"r", num(a ? "mixture.r_A" : "mixture.r_B"),
                    num(a ? "mixture.r_A_err" : "mixture.r_B_err"),
                    fmt::format("mixture {} (psi = {:.3g} rad; this scene psi = {:.3g} rad)", a ? "A" : "B",
                                a ? psi_a : psi_b, psi)});
  } else {
    refs.push_back({"lambda", num("monodisperse.lambda_fit"), kNaN, "Fig. 3a inset (paper form)"});
    if (const toml::array* pairs = t.at_path("monodisperse.friction_to_angle_deg").as_array())
      for (const toml::node& pair : *pairs)
        if (const toml::array* p = pair.as_array(); p && p->size() == 2) {
          const double mu = (*p)[0].value_or(kNaN), angle = (*p)[1].value_or(kNaN);
          if (std::abs(mu - scene.lattice.mu) < 1e-9) {
            refs.push_back({"theta_rep_deg", angle, kNaN, fmt::format("angle of repose of mu = {}", mu)});
            refs.push_back({"theta_outer_slope_deg", angle, kNaN,
                            fmt::format("angle of repose of mu = {} (the slope of the upper part)", mu)});
          }
        }
  }
  return refs;
}

double deviation_sigmas(Measurement ours, const Reference& ref) {
  const double e2 = ours.error * ours.error + (std::isfinite(ref.error) ? ref.error * ref.error : 0.0);
  return e2 > 0 ? (ours.value - ref.value) / std::sqrt(e2) : kNaN;
}

}  // namespace silofill::study
