// `silofill run`: one scene through the whole pipeline — the lattice ensemble, the comparison fits with the
// bootstrap over members, model selection, the continuum steady state with the fitted parameters — into
// DIR/summary.json, DIR/report.md and the figures (docs/compare.md).
#include "command_run.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "checkpointed_ensemble.hpp"
#include "command_support.hpp"
#include "output_directory.hpp"
#include "pile_exchange_law.hpp"
#include "run_constancy.hpp"
#include "run_events.hpp"
#include "run_figures.hpp"
#include "run_support.hpp"
#include "silofill/app/build_info.hpp"
#include "silofill/app/commands.hpp"
#include "silofill/app/lattice_checkpoint.hpp"
#include "silofill/app/output_header.hpp"
#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/figure_files.hpp"
#include "silofill/compare/study.hpp"
#include "silofill/lattice/ensemble.hpp"
#include "silofill/scene/lattice_checks.hpp"
#include "target_ensemble.hpp"

namespace silofill::app {

using scene::Diagnostic;
using scene::lattice_params_of;
using scene::load_scene_file;
using scene::load_scene_text;
using scene::LoadResult;
using scene::resolved_parameters;
using scene::Scene;

namespace {

namespace fs = std::filesystem;
using compare::Measurement;
using nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------------
// The paper's values and the deviation of ours.

struct Reference {
  std::string name;                   // "r", "v0", ...
  double value = kNaN, error = kNaN;  // error NaN: the paper gives none
  std::string source;
};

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

// ---------------------------------------------------------------------------------------------------
// Headline numbers: the fit on all members with the bootstrap standard error beside the fit's own.

struct Headline {
  std::string name, unit;
  Measurement fit;  // value and the fit's (unscaled) error
  double bootstrap_se = kNaN;
  int bootstrap_undefined = 0;
  Measurement best() const {  // the error reported: bootstrap when there is one
    return {fit.value, std::isfinite(bootstrap_se) ? bootstrap_se : fit.error};
  }
};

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

// The headline numbers a --target may name (NAME_err=VALUE).
const std::vector<std::string>& target_quantities() {
  static const std::vector<std::string> q{
      "theta_rep_deg", "gamma", "v0", "a", "lambda_paper", "lambda_minus", "lambda_conservative", "r"};
  return q;
}

ordered_json measurement_json(double value, double error) {
  return {{"value", std::isfinite(value) ? ordered_json(value) : ordered_json(nullptr)},
          {"err", std::isfinite(error) ? ordered_json(error) : ordered_json(nullptr)}};
}

ordered_json finite_or_null(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json table_json(const compare::ModelTable& t) {
  ordered_json rows = ordered_json::array();
  for (const compare::ModelRow& r : t.rows)
    rows.push_back({{"model", r.name},
                    {"k", r.k},
                    {"chi2", finite_or_null(r.chi2)},
                    {"dof", r.dof},
                    {"chi2_per_dof", finite_or_null(r.chi2_per_dof)},
                    {"aic", finite_or_null(r.aic)},
                    {"delta_aic", finite_or_null(r.delta_aic)},
                    {"weight", finite_or_null(r.weight)},
                    {"valid", r.valid},
                    {"note", r.note}});
  ordered_json j = {{"rows", rows}};
  j["best"] = t.best >= 0 ? ordered_json(t.best_name()) : ordered_json(nullptr);
  j["verdict"] = t.best >= 0 ? t.verdict() : std::string("no valid model");
  return j;
}

// ---------------------------------------------------------------------------------------------------
// The report.

std::string fmt_value(double v, double e) {
  if (!std::isfinite(v)) return "—";
  if (!std::isfinite(e)) return fmt::format("{:.4g}", v);
  return fmt::format("{:.4g} ± {:.2g}", v, e);
}

std::string report_markdown(const Scene& scene, const compare::Study& st, const std::vector<Headline>& heads,
                            const std::vector<Reference>& refs, const std::vector<fs::path>& figures,
                            const std::string& command_line) {
  std::string md;
  md += fmt::format("# silofill run: {}\n\n", markdown_text(scene.name));
  md += fmt::format("{}\n\n", markdown_text(scene.description));
  md += fmt::format(
      "- command: `{}`\n- scene source: {}\n- silofill {} ({})\n- seed {}, {} members, bootstrap: {} "
      "resamples (seed {})\n- wall times: timing.json (the one file that differs between identical "
      "runs)\n\n",
      command_line, scene.source, version(), git_describe(), scene.lattice.seed, st.members,
      st.bootstrap.resamples, st.bootstrap.seed);
  md += "## Fitted values against the paper\n\n";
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
  const compare::OneSpeciesStudy& o = st.one;
  md += fmt::format(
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
  if (st.mixture) {
    const compare::MixtureStudy& m = st.mix;
    md += "\n## Mixture\n\n";
    if (m.ok) {
      md += fmt::format(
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
            m.fixed_window.range.x_lo, m.fixed_window.range.x_hi, m.fixed_window.r.value,
            m.fixed_window.r.error, m.fixed_window.global.chi2_per_dof(),
            m.fixed_window.range.last - m.fixed_window.range.first + 1);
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
    } else {
      md += "- no well-defined range for r.\n";
    }
    md += constancy_text(m);
  }
  md += "\n## Model selection\n\nVelocity-correction forms (R(x) on the profile window):\n\n```\n";
  md += o.velocity_forms.rows.empty() ? std::string("not fitted\n") : compare::to_text(o.velocity_forms);
  md += "```\n";
  if (st.mixture) {
    md += "\nExchange closures (logit f on the closure range, first-pass errors):\n\n```\n";
    md += st.mix.closures_ok ? compare::to_text(st.mix.closure_table) : std::string("not fitted\n");
    md += "```\n";
  }
  md += "\n## Continuum overlay\n\n" + st.overlay.note +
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
  std::vector<std::string> notes = o.notes;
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
  for (const auto& [k, v] : resolved_parameters(scene)) md += fmt::format("| {} | {} |\n", k, v);
  return md;
}

}  // namespace

std::optional<Scene> run_scene(const RunOptions& options, std::ostream& err) {
  LoadResult loaded =
      options.scene_text
          ? load_scene_text(options.scene_text->first, options.scene_text->second, options.scene.overrides)
      : options.scene.file
          ? load_scene_file(*options.scene.file, options.scene.overrides)
          : load_scene_text(run_default_scene_text(), "<built-in run default: mixture-small>",
                            options.scene.overrides);
  for (const Diagnostic& d : loaded.problems) fmt::print(err, "{}\n", d.format());
  if (!loaded.scene) return std::nullopt;
  Scene scene = *loaded.scene;
  if (options.members) scene.lattice.members = *options.members;
  if (options.seed) scene.lattice.seed = *options.seed;
  if (options.bootstrap < 0 || options.bootstrap == 1) {
    fmt::print(err, "silofill run: --bootstrap {}: expected 0 (none) or at least 2 resamples\n",
               options.bootstrap);
    return std::nullopt;
  }
  return scene;
}

fs::path run_dir(const RunOptions& options, const Scene& scene) {
  return options.out_dir.value_or(options.scene.file ? fs::path("out") / scene.name
                                                     : fs::path("silofill-out"));
}

std::optional<std::vector<Target>> run_targets(const std::vector<std::string>& texts, std::ostream& err) {
  std::vector<Target> targets;
  for (const std::string& t : texts) {
    std::string problem;
    const std::optional<Target> target = parse_target(t, target_quantities(), problem);
    if (!target) {
      fmt::print(err, "silofill: {}\n", problem);
      return std::nullopt;
    }
    targets.push_back(*target);
  }
  return targets;
}

std::vector<compare::Measurement> headline_measurements(const lattice::EnsembleProfiles& ensemble,
                                                        const Scene& scene, int bootstrap,
                                                        const std::vector<std::string>& names) {
  compare::StudyOptions so;
  so.slope_window = scene.lattice.slope_window;
  so.bootstrap_resamples = bootstrap;
  so.bootstrap_seed = scene.lattice.seed;
  so.run_continuum = false;
  const std::vector<Headline> h = headlines(compare::analyse(ensemble, scene.theory, scene.pde, so));
  std::vector<compare::Measurement> m;
  for (const std::string& name : names) {
    const auto it = std::find_if(h.begin(), h.end(), [&](const Headline& x) { return x.name == name; });
    if (it == h.end()) throw std::invalid_argument("headline_measurements: no headline number " + name);
    m.push_back(it->best());
  }
  return m;
}

std::vector<double> target_errors(const lattice::EnsembleProfiles& ensemble, const Scene& scene,
                                  int bootstrap, const std::vector<Target>& targets) {
  std::vector<std::string> names;
  for (const Target& t : targets) names.push_back(t.quantity);
  std::vector<double> se;
  for (const compare::Measurement& m : headline_measurements(ensemble, scene, bootstrap, names))
    se.push_back(m.error);
  return se;
}

int run_pipeline_command(const RunOptions& options, std::ostream& out, std::ostream& err) {
  const auto start = std::chrono::steady_clock::now();
  std::optional<Scene> loaded_scene = run_scene(options, err);
  if (!loaded_scene) return kExitBadInput;
  Scene scene = *loaded_scene;
  const std::optional<lattice::LatticeParams> params = lattice_params_of(scene, err);
  if (!params) return kExitBadInput;
  const fs::path dir = run_dir(options, scene);
  const std::string command_line = result_relevant_command_line(options.command_line);
  // A reproduce's scene may not have started when it is resumed: then its DIR is claimed afresh.
  const auto claim = claim_output_directory(dir, "run",
                                            !options.resume           ? ClaimMode::fresh
                                            : options.resume_optional ? ClaimMode::continue_
                                                                      : ClaimMode::resume,
                                            err);
  if (!claim) return kExitBadInput;

  const int threads =
      options.threads.value_or(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  compare::StudyOptions so;
  so.slope_window = scene.lattice.slope_window;
  so.bootstrap_resamples = options.bootstrap;
  so.bootstrap_seed = scene.lattice.seed;
  so.continuum_cost = options.plot;  // the figure is the point of it

  const std::optional<std::vector<Target>> parsed_targets = run_targets(options.targets, err);
  if (!parsed_targets) return kExitBadInput;
  const std::vector<Target>& targets = *parsed_targets;
  if (!targets.empty() && (options.checkpoint_every > 0 || options.resume)) {
    fmt::print(err,
               "silofill run: --target cannot be combined with --checkpoint-every (a targeted run has no "
               "fixed member count to checkpoint)\n");
    return kExitBadInput;
  }
  int code = kExitOk;
  std::optional<lattice::EnsembleProfiles> ensemble;
  TargetOutcome targeted;
  if (targets.empty()) {
    ensemble = run_checkpointed_ensemble(
        *params, threads,
        {"silofill run", dir, options.resume_file_dir.value_or(dir), options.args, options.checkpoint_every,
         options.resume, options.resume_optional, checkpoint_binding(scene)},
        err, code);
    if (!ensemble) return code;
  } else {
    // Each round's errors are those the run reports: the same analysis and bootstrap, without the
    // continuum overlay, so the final errors are the last round's.
    auto errors = [&](const lattice::EnsembleProfiles& ens) {
      return target_errors(ens, scene, options.bootstrap, targets);
    };
    const StopSignal stop;
    try {
      targeted = run_to_target(*params, threads, targets, options.members.value_or(8), options.max_members,
                               errors, &stop.flag(), err);
    } catch (const lattice::Interrupted& stopped) {
      fmt::print(err, "silofill run: {}; a targeted run writes no checkpoint\n", stopped.what());
      return kExitInterrupted;
    } catch (const std::exception& ex) {
      fmt::print(err, "silofill run: the comparison failed: {}\n", ex.what());
      return kExitBadInput;
    }
    ensemble = std::move(targeted.ensemble);
    scene.lattice.members = targeted.rounds.back().members;  // recorded with the resolved parameters
  }
  const lattice::EnsembleProfiles& e = *ensemble;
  const double lattice_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  compare::Study st;
  try {
    st = compare::analyse(e, scene.theory, scene.pde, so);
  } catch (const std::exception& ex) {
    fmt::print(err, "silofill run: the comparison failed: {}\n", ex.what());
    return kExitBadInput;
  }
  std::vector<Headline> heads = headlines(st);
  // Two derived values to compare with the paper's: the lattice's own slope of its outer region (what an
  // angle of repose measures) and v0 along that slope. physics.md defines v as horizontal (diagonal moves
  // count 1/2); if the paper's v0 = 0.9 is the speed along the surface, v0/cos(theta) is the number to set
  // beside it.
  {
    const Measurement slope{e.theta_rep, e.theta_rep_err};
    heads.push_back({"theta_outer_slope_deg", "degrees", {degrees(slope.value), degrees(slope.error)}});
    const Headline& v0 = heads[2];
    const double c = std::cos(slope.value), t = std::tan(slope.value);
    const Measurement v = v0.best();
    heads.push_back({"v0_along_slope",
                     "lattice constants per step",
                     {v.value / c, std::hypot(v.error / c, v.value * t / c * slope.error)}});
  }
  std::vector<Reference> refs;
  try {
    refs = paper_references(scene);
  } catch (const std::exception& ex) {
    fmt::print(err, "silofill run: data/reference/paper-values.toml: {}\n", ex.what());
    return kExitBadInput;
  }

  std::vector<std::string> provenance = {
      fmt::format("silofill {} ({}): {}", version(), git_describe(), command_line),
      fmt::format("scene '{}' ({}), seed {}, {} members", scene.name, scene.source, scene.lattice.seed,
                  st.members)};
  for (const auto& [k, v] : resolved_parameters(scene)) provenance.push_back(fmt::format("{} = {}", k, v));

  std::vector<fs::path> figures;
  if (options.plot)
    figures = write_run_figures(dir, scene, e, st, provenance, params->columns, params->particles);

  // summary.json
  ordered_json s;
  s["silofill"] = {{"version", version()}, {"git", git_describe()}, {"command", command_line}};
  s["scene"] = {{"name", scene.name}, {"source", scene.source}};
  s["seed"] = scene.lattice.seed;
  s["members"] = st.members;
  s["events"] = event_counts_json(e);
  if (!targets.empty()) {
    ordered_json t = {{"reached", targeted.reached},
                      {"targets", ordered_json::object()},
                      {"rounds", ordered_json::array()}};
    for (const Target& x : targets) t["targets"][x.quantity + "_err"] = x.value;
    for (const TargetRound& round : targeted.rounds) {
      ordered_json row = {{"members", round.members}};
      for (std::size_t k = 0; k < targets.size(); ++k)
        row[targets[k].quantity + "_err"] = finite_or_null(round.errors[k]);
      t["rounds"].push_back(row);
    }
    s["target"] = t;
  }
  const auto head = [&](const char* name) -> const Headline& {
    for (const Headline& h : heads)
      if (h.name == name) return h;
    throw std::logic_error(name);
  };
  const Headline& r = head("r");
  s["r"] = finite_or_null(r.fit.value);
  s["r_err"] = finite_or_null(r.best().error);
  s["r_err_fit"] = finite_or_null(r.fit.error);
  s["r_err_scaled"] = finite_or_null(st.mix.ok ? st.mix.exponent.r_scaled.error : kNaN);
  s["r_range"] = st.mix.ok ? ordered_json::array({st.mix.exponent.range.x_lo, st.mix.exponent.range.x_hi})
                           : ordered_json(nullptr);
  s["r_range_reason"] = st.mixture ? st.mix.exponent.range.reason : std::string("one species");
  const bool fw = st.mixture && st.mix.fixed_window_ok;
  const compare::MixtureExponentFit& fwf = st.mix.fixed_window;
  s["r_fixed_window"] = finite_or_null(fw ? fwf.r.value : kNaN);
  s["r_fixed_window_err"] = finite_or_null(fw ? fwf.r.error : kNaN);
  s["r_fixed_window_chi2_per_dof"] = finite_or_null(fw ? fwf.global.chi2_per_dof() : kNaN);
  s["r_fixed_window_range"] =
      fw ? ordered_json::array({fwf.range.x_lo, fwf.range.x_hi}) : ordered_json(nullptr);
  if (st.mixture) s["r_constancy"] = constancy_json(st.mix);
  s["theta_rep_deg"] = finite_or_null(head("theta_rep_deg").fit.value);
  s["theta_rep_deg_err"] = finite_or_null(head("theta_rep_deg").best().error);
  // The lattice's own angle of the outer region (the slope of h there), beside the extrapolated theta_rep.
  s["theta_outer_slope_deg"] = finite_or_null(degrees(e.theta_rep));
  s["theta_outer_slope_deg_err"] = finite_or_null(degrees(e.theta_rep_err));
  // The exchange law's theta_rep, the angle at which the exchange vanishes (docs/calibration.md).
  s["exchange_law"] = exchange_law_json(pile_exchange_law(e, *params));
  s["outer_region"] = {{"x", ordered_json::array({st.one.outer_lo, st.one.outer_hi})},
                       {"found", st.one.region.found},
                       {"p_value", finite_or_null(st.one.region.p_value)},
                       {"reason", st.one.region.reason}};
  s["gamma"] = finite_or_null(head("gamma").fit.value);
  s["gamma_err"] = finite_or_null(head("gamma").best().error);
  ordered_json lambda = ordered_json::object();
  if (st.one.rt.empty())
    for (const char* form : {"paper", "minus", "conservative"})
      lambda[form] = {{"value", nullptr},
                      {"err", nullptr},
                      {"err_fit", nullptr},
                      {"status", "not fitted"},
                      {"message", "see notes"}};
  for (std::size_t f = 0; f < st.one.rt.size(); ++f) {
    const compare::RtFormFit& rf = st.one.rt[f];
    const Headline& h = heads[4 + f];
    lambda[std::string(continuum::to_string(rf.form))] = {
        {"value", finite_or_null(rf.lambda.value)},
        {"err", finite_or_null(h.best().error)},
        {"err_fit", finite_or_null(rf.lambda.error)},
        {"status", std::string(compare::to_string(rf.status))},
        {"message", rf.message}};
  }
  s["lambda"] = lambda;
  s["lambda_from_velocity"] = measurement_json(st.one.lambda_velocity.value, st.one.lambda_velocity.error);
  s["v0"] = finite_or_null(head("v0").fit.value);
  s["v0_err"] = finite_or_null(head("v0").best().error);
  s["a"] = finite_or_null(head("a").fit.value);
  s["a_err"] = finite_or_null(head("a").best().error);
  s["errors"] = st.bootstrap.resamples > 0
                    ? "bootstrap over members (*_err); *_err_fit from the ensemble errors"
                    : "fit errors from the ensemble standard errors (no bootstrap)";
  s["model_selection"] = {
      {"velocity_forms", table_json(st.one.velocity_forms)},
      {"closures", st.mix.closures_ok ? table_json(st.mix.closure_table) : ordered_json(nullptr)}};
  ordered_json paper = ordered_json::array();
  for (const Reference& ref : refs) {
    ordered_json j = {{"quantity", ref.name},
                      {"paper", finite_or_null(ref.value)},
                      {"paper_err", finite_or_null(ref.error)},
                      {"source", ref.source}};
    for (const Headline& h : heads)
      if (h.name == ref.name || (ref.name == "lambda" && h.name == "lambda_paper")) {
        j["ours"] = finite_or_null(h.fit.value);
        j["ours_err"] = finite_or_null(h.best().error);
        j["deviation_sigma"] = finite_or_null(deviation_sigmas(h.best(), ref));
      }
    paper.push_back(j);
  }
  s["paper_comparison"] = paper;
  if (st.mixture && st.mix.ok) {
    s["phi_comparison"] = {{"chi2", st.mix.phi.chi2},
                           {"chi2_closed_form", st.mix.phi.chi2_closed},
                           {"points", st.mix.phi.points},
                           {"p_value", finite_or_null(st.mix.phi.p_value())}};
    if (st.mix.flux_ok)
      s["flux_check"] = {
          {"flux_chi2_per_dof", finite_or_null(st.mix.flux_linearity.proportional.chi2_per_dof())},
          {"R_chi2_per_dof", finite_or_null(st.mix.R_linearity.proportional.chi2_per_dof())}};
  }
  s["continuum"] = {{"ok", st.overlay.ok}, {"steady", st.overlay.steady}, {"note", st.overlay.note}};
  ordered_json notes = ordered_json::array();
  for (const std::string& n : st.one.notes) notes.push_back(n);
  for (const std::string& n : st.mix.notes) notes.push_back(n);
  s["notes"] = notes;
  s["parameters"] = resolved_parameters_json(scene);
  std::vector<std::string> outputs;
  for (const fs::path& f : figures) outputs.push_back(f.string());
  outputs.push_back((dir / "report.md").string());
  outputs.push_back((dir / "summary.json").string());
  outputs.push_back((dir / "timing.json").string());
  s["outputs"] = outputs;
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string report = report_markdown(scene, st, heads, refs, figures, command_line);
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
  compare::write_file_atomically(dir / "report.md", report);
  compare::write_file_atomically(dir / "summary.json", s.dump(2) + "\n");
  // Timings, the one thing that differs between identical runs, are kept out of summary.json.
  // Particle moves (mover streaming steps) per wall second of the ensemble, all threads together; for a
  // resumed run only the members run since are in the time, so the rate is not comparable.
  std::int64_t moves = 0;
  for (const lattice::MemberProfiles& m : e.members) moves += m.counters.moves;
  ordered_json timing = {
      {"lattice_seconds", lattice_seconds},
      {"continuum_seconds", st.overlay.seconds},
      {"wall_seconds", total},
      {"threads", threads},
      {"particle_moves", moves},
      {"moves_per_second",
       options.resume ? ordered_json(nullptr) : ordered_json(static_cast<double>(moves) / lattice_seconds)}};
  if (!st.overlay.cost.points.empty()) {
    timing["continuum_cost"] = ordered_json::array();
    for (const compare::CostPoint& c : st.overlay.cost.points)
      timing["continuum_cost"].push_back({{"N", c.N}, {"seconds", c.seconds}, {"error", c.error}});
  }
  if (!targeted.rounds.empty()) {
    timing["target_rounds"] = ordered_json::array();
    for (const TargetRound& round : targeted.rounds)
      timing["target_rounds"].push_back({{"members", round.members}, {"seconds", round.seconds}});
  }
  compare::write_file_atomically(dir / "timing.json", timing.dump(2) + "\n");
  if (!targets.empty())
    if (const std::optional<std::string> check = plan_check(dir))
      fmt::print(out, "silofill run: {}\n", *check);

  if (options.outcome) {
    RunOutcome& o = *options.outcome;
    o.scene_name = scene.name;
    o.L = st.L;
    o.summary_path = dir / "summary.json";
    const compare::LocalExponent& l = st.mix.exponent.local;
    if (st.mix.ok && l.x.size() == l.r.size()) {
      o.x = l.x;
      o.r_local = l.r;
      o.r_local_err = l.r_err;
      o.in_range = l.in_range;
      o.r = st.mix.exponent.r;
      o.r_range = {st.mix.exponent.range.x_lo, st.mix.exponent.range.x_hi};
    }
  }
  remove_checkpoint(dir);  // complete: nothing left to resume
  fmt::print(out, "silofill run: scene '{}' ({}), {} members x {} particles, seed {}\n", scene.name,
             scene.source, st.members, params->particles, scene.lattice.seed);
  for (const Headline& h : heads)
    if (std::isfinite(h.fit.value))
      fmt::print(out, "  {} = {}\n", h.name, fmt_value(h.fit.value, h.best().error));
  if (st.mix.ok)
    fmt::print(out, "  r range x in [{:.1f}, {:.1f}]\n", st.mix.exponent.range.x_lo,
               st.mix.exponent.range.x_hi);
  if (st.one.velocity_forms.best >= 0)
    fmt::print(out, "  velocity forms: {}\n", st.one.velocity_forms.verdict());
  if (st.mix.closures_ok && st.mix.closure_table.best >= 0)
    fmt::print(out, "  closures: {}\n", st.mix.closure_table.verdict());
  fmt::print(out, "  lattice {:.2f} s, total {:.2f} s\n", lattice_seconds, total);
  for (const std::string& f : outputs) fmt::print(out, "  wrote {}\n", f);
  return kExitOk;
}

}  // namespace silofill::app
