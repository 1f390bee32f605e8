#include "run_report.hpp"

#include <fmt/format.h>

#include <cmath>

#include "run_constancy.hpp"
#include "run_joint.hpp"
#include "silofill/study/build_info.hpp"
#include "silofill/study/output_header.hpp"
#include "silofill/study/support.hpp"

namespace silofill::study {

using scene::Scene;

namespace {

namespace fs = std::filesystem;

std::string report_head(const Scene& scene, const compare::Study& st, const std::string& command_line) {
  std::string md;
  md += fmt::format("# silofill run: {}\n\n", markdown_text(scene.name));
  md += fmt::format("{}\n\n", markdown_text(scene.description));
  md += fmt::format(
      "- command: `{}`\n- scene source: {}\n- silofill {} ({})\n- seed {}, {} members, bootstrap: {} "
      "resamples (seed {})\n- wall times: timing.json (the one file that differs between identical "
      "runs)\n\n",
      command_line, scene.source, version(), git_describe(), scene.lattice.seed, st.members,
      st.bootstrap.resamples, st.bootstrap.seed);
  return md;
}

std::string fitted_values_section(const std::vector<Headline>& heads, const std::vector<Reference>& refs) {
  std::string md = "## Fitted values against the paper\n\n";
  md +=
      "Errors: the bootstrap standard error over members (σ_boot) where there is one, else the fit's own "
      "(σ_fit, from the ensemble standard errors). Deviation = (ours − paper)/√(σ² + σ_paper²); no deviation "
      "where neither side has an error.\n\n";
  md +=
      "| quantity | unit | ours (fit ± σ_fit) | σ_boot | paper | deviation (σ) "
      "|\n|---|---|---|---|---|---|\n";
  for (const Headline& h : heads) {
    std::string paper = "—", dev = "—";
    std::string key = h.name == "lambda_paper" ? "lambda" : h.name;
    for (const Reference& r : refs)
      if (r.name == key && std::isfinite(r.value)) {
        paper = fmt_value(r.value, r.error) + " (" + r.source + ")";
        const double d = deviation_sigmas(h.best(), r);
        if (std::isfinite(d)) dev = fmt::format("{:+.2f}", d);
      }
    md +=
        fmt::format("| {} | {} | {} | {} | {} | {} |\n", h.name, h.unit, fmt_value(h.fit.value, h.fit.error),
                    std::isfinite(h.bootstrap_se) ? fmt::format("{:.2g}", h.bootstrap_se) : "—", paper, dev);
  }
  return md;
}

std::string windows_text(const compare::OneSpeciesStudy& o) {
  std::string md = fmt::format(
      "\nWindows: outer region x ∈ [{:.1f}, {:.1f}] (θ_rep, γ = v/c with v = {:.4g} ± {:.2g} its "
      "mean velocity; {}{}); profile window x ∈ [{:.1f}, {:.1f}] (R, v, R_t).\n",
      o.outer_lo, o.outer_hi, o.v_outer.value, o.v_outer.error,
      o.region.found ? "" : "no region passed: ", o.region.reason, o.x_lo, o.x_hi);
  if (o.linearity.line.points > 0)
    md += fmt::format(
        "Linearity of R(x): R = b x + c gives c/b = {:.3g} ± {:.2g} lattice constants (c/σ_c = "
        "{:.2f}); R = b x has χ²/dof = {:.3g}, largest |pull| {:.2f} at x = {:.1f}. "
        "λ from v(x) = v0 − a/x: {}.\n",
        o.linearity.offset.value, o.linearity.offset.error, o.linearity.intercept_pull(),
        o.linearity.proportional.chi2_per_dof(), o.linearity.proportional_deviation.max_abs_pull,
        o.linearity.proportional_deviation.max_abs_pull_x,
        fmt_value(o.lambda_velocity.value, o.lambda_velocity.error));
  return md;
}

std::string mixture_exponent_text(const Scene& scene, const compare::MixtureStudy& m) {
  std::string md = fmt::format(
      "- r = {:.4g} ± {:.2g} (fit; χ²/dof-scaled {:.2g}) on x ∈ [{:.1f}, {:.1f}]; logit f at L = "
      "{:.3g} ± {:.2g} against ln(Q_up/Q_dn) = {:.3g}.\n",
      m.exponent.r.value, m.exponent.r.error, m.exponent.r_scaled.error, m.exponent.range.x_lo,
      m.exponent.range.x_hi, m.exponent.logit_at_L.value, m.exponent.logit_at_L.error,
      std::log(scene.theory.mixture->Q_up / scene.theory.mixture->Q_dn));
  md += "- range criterion (automatic, docs/fits.md): " + m.exponent.range.reason + "\n";
  if (m.fixed_window_ok)
    md += fmt::format(
        "- one r across the pile? Over the fixed window x ∈ [{:.1f}, {:.1f}]: r = {:.4g} ± {:.2g}, "
        "χ²/dof = {:.3g} ({} columns; the issue's test is χ²/dof ≤ 3).\n",
        m.fixed_window.range.x_lo, m.fixed_window.range.x_hi, m.fixed_window.r.value, m.fixed_window.r.error,
        m.fixed_window.global.chi2_per_dof(), m.fixed_window.range.last - m.fixed_window.range.first + 1);
  md += fmt::format(
      "- Φ_up predicted from r against the measured Φ_up on the range ({} points): Eq. 6 with the "
      "measured R_up/R per column χ² = {:.4g} (p = {:.3g}); the closed form of Eqs. 4–7 with the fitted "
      "logit f(L) χ² = {:.4g}.\n",
      m.phi.points, m.phi.chi2, m.phi.p_value(), m.phi.chi2_closed);
  if (m.flux_ok)
    md += fmt::format(
        "- v_up R_up + v_dn R_dn = b x: χ²/dof = {:.3g}; R = b x: χ²/dof = {:.3g} (same range; "
        "the paper finds the flux closer to proportional).\n",
        m.flux_linearity.proportional.chi2_per_dof(), m.R_linearity.proportional.chi2_per_dof());
  return md;
}

std::string mixture_section(const Scene& scene, const compare::MixtureStudy& m) {
  std::string md = "\n## Mixture\n\n";
  md += m.ok ? mixture_exponent_text(scene, m) : std::string("- no well-defined range for r.\n");
  return md + constancy_text(m);
}

std::string model_selection_section(const compare::Study& st) {
  const compare::OneSpeciesStudy& o = st.one;
  std::string md = "\n## Model selection\n\nVelocity-correction forms (R(x) on the profile window):\n\n```\n";
  md += o.velocity_forms.rows.empty() ? std::string("not fitted\n") : compare::to_text(o.velocity_forms);
  md += "```\n";
  if (st.mixture) {
    md += "\nExchange closures (logit f on the closure range, first-pass errors):\n\n```\n";
    md += st.mix.closures_ok ? compare::to_text(st.mix.closure_table) : std::string("not fitted\n");
    md += "```\n";
  }
  return md;
}

std::string overlay_section(const compare::Study& st) {
  std::string md = "\n## Continuum overlay\n\n" + st.overlay.note +
                   fmt::format(" ({}; its wall time in timing.json).\n",
                               st.overlay.ok ? (st.overlay.steady ? "steady" : "not steady") : "failed");
  if (!st.overlay.cost.points.empty()) {
    md += fmt::format(
        "\nWhat its accuracy costs (continuum-cost.png; the times are in the figure and timing.json): the "
        "profile error where the lattice is compared, against N = {} cells.\n\n| N | error | "
        "|\n|---|---|---|\n",
        st.overlay.cost.reference_N);
    for (const compare::CostPoint& c : st.overlay.cost.points)
      md +=
          fmt::format("| {} | {:.2g} | {} |\n", c.N, c.error, c.is_default ? "the scene's continuum.N" : "");
    for (const std::string& n : st.overlay.cost.notes) md += "- not measured: " + n + "\n";
  } else if (!st.overlay.cost.notes.empty()) {
    md += "\nWhat its accuracy costs was not measured:\n\n";
    for (const std::string& n : st.overlay.cost.notes) md += "- " + n + "\n";
  }
  return md;
}

std::string closing_sections(const Scene& scene, const compare::Study& st,
                             const std::vector<fs::path>& figures) {
  std::string md;
  std::vector<std::string> notes = st.one.notes;
  notes.insert(notes.end(), st.mix.notes.begin(), st.mix.notes.end());
  if (!notes.empty()) {
    md += "\n## Notes\n\n";
    for (const std::string& n : notes) md += "- " + n + "\n";
  }
  md +=
      "\n## Figures\n\nEach PNG has its data (.csv) and gnuplot script (.gp) beside it (`gnuplot "
      "fig3a.gp`).\n\n";
  for (const fs::path& f : figures)
    if (f.extension() == ".png") md += fmt::format("![{0}]({0})\n\n", f.filename().string());
  md += "## Resolved parameters\n\n| key | value |\n|---|---|\n";
  for (const auto& [k, v] : scene::resolved_parameters(scene)) md += fmt::format("| {} | {} |\n", k, v);
  return md;
}

// The lattice's own angle of its outer region, at the end of the section that holds the windows.
void insert_outer_slope_line(std::string& report, const lattice::EnsembleProfiles& e) {
  const std::string slope_line = fmt::format(
      "The lattice's own angle of its outer region [0.5 L, 0.9 L) (the slope of h there): {:.2f} ± {:.2f} "
      "degrees; θ_rep above is the extrapolation of θ(x) = θ_rep − c/x to 1/x → 0 over the outer region "
      "chosen in it.\n",
      degrees(e.theta_rep), degrees(e.theta_rep_err));
  const std::size_t windows = report.find("Windows:");
  const std::size_t next = windows == std::string::npos ? windows : report.find("\n## ", windows);
  if (next == std::string::npos)
    report += "\n" + slope_line;
  else
    report.insert(next + 1, slope_line + "\n");
}

}  // namespace

std::string run_report(const RunRecord& run) {
  const compare::Study& st = run.study;
  std::string md = report_head(run.scene, st, run.command_line);
  md += fitted_values_section(run.heads, run.refs);
  md += windows_text(st.one);
  if (st.mixture) md += mixture_section(run.scene, st.mix);
  md += model_selection_section(st);
  md += joint_fit_section(st, run.ensemble);
  md += overlay_section(st);
  md += closing_sections(run.scene, st, run.figures);
  insert_outer_slope_line(md, run.ensemble);
  return md;
}

}  // namespace silofill::study
