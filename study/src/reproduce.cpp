// `silofill reproduce`: the paper's scenes through `silofill run`, then one report over all of them — every
// fitted value beside the paper's with its deviation, the model selection of each scene — and the paper's
// Fig. 5 (r(x) of mixtures A and B in one figure). docs/compare.md.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "run_support.hpp"
#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/figure_files.hpp"
#include "silofill/study/build_info.hpp"
#include "silofill/study/exit_codes.hpp"
#include "silofill/study/lattice_checkpoint.hpp"
#include "silofill/study/output_directory.hpp"
#include "silofill/study/run.hpp"
#include "silofill/study/scene_selection.hpp"
#include "silofill/study/support.hpp"

namespace silofill::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ordered_json read_json(const fs::path& p) {
  std::optional<ordered_json> j = read_json_file(p);
  if (!j) throw compare::OutputError("cannot read " + p.string() + " as JSON");
  return *std::move(j);
}

std::string num(const ordered_json& j) {
  return j.is_number() ? fmt::format("{:.4g}", j.get<double>()) : "—";
}

std::string value_pm(const ordered_json& v, const ordered_json& e) {
  if (!v.is_number()) return "—";
  return e.is_number() ? fmt::format("{:.4g} ± {:.2g}", v.get<double>(), e.get<double>()) : num(v);
}

const ordered_json& field(const ordered_json& j, const char* key) {
  static const ordered_json null_json;
  return j.contains(key) ? j[key] : null_json;
}

// The paper's r for a scene (from its summary's paper comparison), NaN if the paper has none.
std::pair<double, double> paper_r(const ordered_json& summary) {
  for (const ordered_json& row : field(summary, "paper_comparison"))
    if (row.value("quantity", "") == "r" && row["paper"].is_number())
      return {row["paper"].get<double>(),
              row["paper_err"].is_number() ? row["paper_err"].get<double>() : kNaN};
  return {kNaN, kNaN};
}

// Paper Fig. 5: the local r(x) of every mixture scene against x/L, its global r over its range, and the
// paper's r, one colour per scene.
std::vector<fs::path> combined_fig5(const fs::path& dir, const std::vector<RunOutcome>& runs,
                                    const std::vector<ordered_json>& summaries, const std::string& command) {
  static const char* const colours[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd"};
  compare::FigureSpec f;
  f.comments = {"silofill reproduce: " + command};
  f.title = "Segregation exponent r(x) of the mixtures (paper Fig. 5)";
  f.main = {"local r(x) = d ln(R_up/R_dn)/d ln x; filled: in each scene's automatic range; dashed: the paper",
            "x/L (x from the far wall)",
            "r (dimensionless)",
            {},
            "top right"};
  std::vector<double> all;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunOutcome& o = runs[k];
    if (o.r_local.empty()) continue;
    const std::string c = colours[k % 4];
    compare::PlotSeries in{o.scene_name + ": in range", {}, {}, {}, "points pt 7 ps 0.7 lc rgb '" + c + "'"};
    compare::PlotSeries outside{
        o.scene_name + ": outside", {}, {}, {}, "points pt 6 ps 0.5 lc rgb '" + c + "'"};
    for (std::size_t i = 0; i < o.x.size(); ++i) {
      compare::PlotSeries& s = i < o.in_range.size() && o.in_range[i] ? in : outside;
      s.x.push_back(o.x[i] / o.L);
      s.y.push_back(o.r_local[i]);
      s.err.push_back(o.r_local_err[i]);
      if (std::isfinite(o.r_local[i])) all.push_back(o.r_local[i]);
    }
    f.main.series.push_back(outside);
    f.main.series.push_back(in);
    const double lo = o.r_range.first / o.L, hi = o.r_range.second / o.L;
    f.main.series.push_back({fmt::format("{}: r = {:.3f} +- {:.3f}", o.scene_name, o.r.value, o.r.error),
                             {lo, hi},
                             {o.r.value, o.r.value},
                             {},
                             "lines lw 3 lc rgb '" + c + "'"});
    const auto [pr, pe] = paper_r(summaries[k]);
    if (std::isfinite(pr))
      f.main.series.push_back({fmt::format("{}: paper {:.2f} +- {:.2f}", o.scene_name, pr, pe),
                               {0.0, 1.0},
                               {pr, pr},
                               {},
                               "lines lw 1 dt 2 lc rgb '" + c + "'"});
  }
  if (f.main.series.empty()) return {};
  if (all.size() >= 5) {
    std::sort(all.begin(), all.end());
    const double q5 = all[all.size() / 20], q95 = all[all.size() - 1 - all.size() / 20];
    const double pad = 0.3 * (q95 - q5) + 0.1;
    f.main.extra = fmt::format("set xrange [0:1]\nset yrange [{}:{}]", std::min(0.0, q5 - pad), q95 + pad);
    f.main.title += "; y: 5-95 % of the values";
  }
  return compare::write_figure(dir, "fig5", f);
}

std::string report(const ReproduceOptions& options, const std::vector<RunOutcome>& runs,
                   const std::vector<ordered_json>& summaries, const std::vector<fs::path>& figure) {
  std::string md = "# silofill reproduce: the paper's scenes\n\n";
  md += fmt::format("- command: `{}`\n- silofill {} ({})\n\n",
                    result_relevant_command_line(options.command_line), version(), git_describe());
  md += "## Headline numbers\n\nErrors: the bootstrap standard error over members where there is one.\n\n";
  md += "| scene | r | r range | θ_rep (deg) | outer slope (deg) | γ | v0 | a | λ (paper form) | report |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const ordered_json& s = summaries[k];
    const std::string& name = runs[k].scene_name;
    const ordered_json& range = field(s, "r_range");
    const ordered_json& lambda = field(s, "lambda");
    md += fmt::format(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | [{}/report.md]({}/report.md) |\n", name,
        value_pm(field(s, "r"), field(s, "r_err")),
        range.is_array() ? fmt::format("[{:.1f}, {:.1f}]", range[0].get<double>(), range[1].get<double>())
                         : "—",
        value_pm(field(s, "theta_rep_deg"), field(s, "theta_rep_deg_err")),
        value_pm(field(s, "theta_outer_slope_deg"), field(s, "theta_outer_slope_deg_err")),
        value_pm(field(s, "gamma"), field(s, "gamma_err")), value_pm(field(s, "v0"), field(s, "v0_err")),
        value_pm(field(s, "a"), field(s, "a_err")),
        lambda.contains("paper") ? value_pm(lambda["paper"]["value"], lambda["paper"]["err"]) : "—", name,
        name);
  }
  md +=
      "\n## Against the paper\n\nEvery value the paper reports for these scenes "
      "(data/reference/paper-values.toml). Deviation = (ours − paper)/√(σ² + σ_paper²).\n\n";
  md += "| scene | quantity | ours | paper | deviation (σ) | paper's source |\n|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < runs.size(); ++k)
    for (const ordered_json& row : field(summaries[k], "paper_comparison"))
      md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", runs[k].scene_name, row.value("quantity", "?"),
                        value_pm(field(row, "ours"), field(row, "ours_err")),
                        value_pm(field(row, "paper"), field(row, "paper_err")),
                        field(row, "deviation_sigma").is_number()
                            ? fmt::format("{:+.2f}", row["deviation_sigma"].get<double>())
                            : "—",
                        row.value("source", ""));
  md +=
      "\n## Model selection\n\n| scene | velocity-correction forms (R(x)) | exchange closures (logit f) |\n";
  md += "|---|---|---|\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const ordered_json& ms = field(summaries[k], "model_selection");
    auto verdict = [&](const char* key) -> std::string {
      const ordered_json& t = field(ms, key);
      return t.is_object() && t.contains("verdict") ? t["verdict"].get<std::string>() : "—";
    };
    md +=
        fmt::format("| {} | {} | {} |\n", runs[k].scene_name, verdict("velocity_forms"), verdict("closures"));
  }
  md += "\nThe full tables (χ², dof, AIC, weights) are in each scene's report.md.\n";
  for (const fs::path& p : figure)
    if (p.extension() == ".png")
      md += fmt::format(
          "\n## Fig. 5: r(x) of both mixtures\n\n![{0}]({0})\n\nData: fig5.csv, script: fig5.gp (`gnuplot "
          "fig5.gp`).\n",
          p.filename().string());
  md +=
      "\nEach scene's directory holds its report.md (every value beside the paper's, the model-selection "
      "tables), summary.json and figures fig2a-fig5 (docs/compare.md).\n";
  return md;
}

}  // namespace

int reproduce_command(const ReproduceOptions& options, std::ostream& out, std::ostream& err) {
  if (options.bootstrap < 0 || options.bootstrap == 1) {
    fmt::print(err, "silofill reproduce: --bootstrap {}: expected 0 (none) or at least 2 resamples\n",
               options.bootstrap);
    return kExitBadInput;
  }
  const auto claim = claim_output_directory(options.out_dir, "reproduce",
                                            options.resume ? ClaimMode::resume : ClaimMode::fresh, err);
  if (!claim) return kExitBadInput;
  const StopSignal stop;  // a signal between two scenes stops before the next
  if (options.checkpoint_every > 0 && !options.args.empty()) write_resume_file(options.out_dir, options.args);
  const auto scenes = paper_scenes();
  std::vector<RunOutcome> runs(scenes.size());
  std::vector<ordered_json> summaries;
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    const auto& [name, text] = scenes[k];
    RunOptions run;
    run.scene.overrides = options.overrides;
    run.members = options.members;
    if (!run.members &&
        std::none_of(options.overrides.begin(), options.overrides.end(),
                     [](const std::string& o) { return o.rfind("lattice.members=", 0) == 0; }))
      run.members = kReproduceMembers;
    run.scene_text = std::pair{text, std::string("<built-in paper scene: ") + name + ">"};
    run.out_dir = options.out_dir / name;
    run.threads = options.threads;
    run.bootstrap = options.bootstrap;
    run.plot = options.plot;
    run.command_line = options.command_line;
    run.outcome = &runs[k];
    run.checkpoint_every = options.checkpoint_every;
    run.resume = options.resume;
    run.resume_optional = true;
    run.args = options.args;
    run.resume_file_dir = options.out_dir;
    if (stop.flag().load()) {
      if (!options.args.empty()) write_resume_file(options.out_dir, options.args);
      fmt::print(err, "silofill reproduce: interrupted before {}; continue with `silofill resume {}`\n", name,
                 options.out_dir.string());
      return kExitInterrupted;
    }
    fmt::print(out, "silofill reproduce: {}\n", name);
    const int code = run_pipeline_command(run, out, err);
    if (code != kExitOk) return code;
    summaries.push_back(read_json(runs[k].summary_path));
  }
  std::vector<fs::path> figure;
  if (options.plot) figure = combined_fig5(options.out_dir, runs, summaries, options.command_line);
  for (const fs::path& p : figure) fmt::print(out, "  wrote {}\n", p.string());
  compare::write_file_atomically(options.out_dir / "report.md", report(options, runs, summaries, figure));
  fmt::print(out, "  wrote {}\n", (options.out_dir / "report.md").string());
  remove_checkpoint(options.out_dir);  // complete: nothing left to resume
  return kExitOk;
}

}  // namespace silofill::study
