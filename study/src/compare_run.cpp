// `silofill compare DIR` (compare_run.hpp): a finished run's comparison again, from its saved members,
// through the writers of `silofill run`.
#include "silofill/study/compare_run.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <system_error>
#include <vector>

#include "analysis_timing.hpp"
#include "run_figures.hpp"
#include "run_headlines.hpp"
#include "run_record.hpp"
#include "run_references.hpp"
#include "run_report.hpp"
#include "run_summary.hpp"
#include "run_support.hpp"
#include "saved_run.hpp"
#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/study.hpp"
#include "silofill/study/build_info.hpp"
#include "silofill/study/exit_codes.hpp"
#include "silofill/study/output_directory.hpp"
#include "silofill/study/output_header.hpp"

namespace silofill::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

std::optional<double> fraction(std::string_view s) {
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// A comma-separated list of names, each known to `parse`; nothing (and `problem` set) otherwise.
template <class T, class Parse>
std::optional<std::vector<T>> name_list(const std::string& text, Parse parse, std::string& problem) {
  std::vector<T> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string name = text.substr(start, comma - start);
    const auto v = parse(name);
    if (!v) {
      problem = fmt::format("'{}' is not one of them", name);
      return std::nullopt;
    }
    out.push_back(*v);
    start = comma + 1;
  }
  return out;
}

// The run's study options, with what the re-analysis changes.
std::optional<compare::StudyOptions> study_options(const CompareOptions& o, const SavedRun& run,
                                                   std::ostream& err) {
  compare::StudyOptions so;
  so.slope_window = run.scene.lattice.slope_window;
  so.bootstrap_resamples = o.bootstrap.value_or(run.bootstrap);
  so.bootstrap_seed = run.scene.lattice.seed;
  so.continuum_cost = o.plot;  // as for run: the figure is the point of it
  if (so.bootstrap_resamples < 0 || so.bootstrap_resamples == 1) {
    fmt::print(err, "silofill compare: --bootstrap {}: expected 0 (none) or at least 2 resamples\n",
               so.bootstrap_resamples);
    return std::nullopt;
  }
  if (o.profile_window) {
    std::string problem;
    const auto w = parse_profile_window(*o.profile_window, problem);
    if (!w) {
      fmt::print(err, "silofill compare: --profile-window {}: {}\n", *o.profile_window, problem);
      return std::nullopt;
    }
    so.profile_lo = w->first;
    so.profile_hi = w->second;
  }
  std::string problem;
  if (o.forms) {
    const auto f = name_list<compare::VelocityForm>(*o.forms, compare::velocity_form_from_string, problem);
    if (!f) {
      fmt::print(err, "silofill compare: --forms {}: {} (expected constant, conservative, paper, minus)\n",
                 *o.forms, problem);
      return std::nullopt;
    }
    so.joint_forms = *f;
  }
  if (o.closures) {
    const auto c =
        name_list<compare::MixtureClosure>(*o.closures, compare::mixture_closure_from_string, problem);
    if (!c) {
      fmt::print(err, "silofill compare: --closures {}: {} (expected A, B)\n", *o.closures, problem);
      return std::nullopt;
    }
    so.joint_closures = *c;
  }
  return so;
}

std::vector<std::string> provenance(const SavedRun& run, const fs::path& dir, const std::string& command,
                                    int members) {
  std::vector<std::string> p = {
      fmt::format("silofill {} ({}): {}", version(), git_describe(), command),
      fmt::format("re-analysis of {} without re-running; scene '{}' ({}), seed {}, {} members", dir.string(),
                  run.scene.name, run.scene.source, run.scene.lattice.seed, members)};
  for (const auto& [k, v] : scene::resolved_parameters(run.scene)) p.push_back(fmt::format("{} = {}", k, v));
  return p;
}

std::string report_of(const RunRecord& record, const fs::path& dir, const compare::StudyOptions& so) {
  return fmt::format(
             "> Re-analysis of `{}` (`silofill compare`): its saved members analysed again without "
             "re-running the lattice; profile window [{:.3g} L, {:.3g} L], {} bootstrap resamples. The "
             "snapshots (fig2a, fig2b) are the run's own.\n\n",
             markdown_text(dir.string()), so.profile_lo, so.profile_hi, so.bootstrap_resamples) +
         run_report(record);
}

}  // namespace

std::optional<std::pair<double, double>> parse_profile_window(const std::string& text, std::string& problem) {
  const std::size_t colon = text.find(':');
  const std::optional<double> lo =
      colon == std::string::npos ? std::nullopt : fraction(std::string_view(text).substr(0, colon));
  const std::optional<double> hi =
      colon == std::string::npos ? std::nullopt : fraction(std::string_view(text).substr(colon + 1));
  if (!lo || !hi) {
    problem = "expected LO:HI, two numbers (fractions of L), e.g. 0.2:0.8";
    return std::nullopt;
  }
  if (!(*lo >= 0 && *lo < *hi && *hi <= 1)) {
    problem = "expected 0 <= LO < HI <= 1 (fractions of L)";
    return std::nullopt;
  }
  return std::pair{*lo, *hi};
}

int compare_command(const CompareOptions& o, std::ostream& out, std::ostream& err) {
  const auto start = std::chrono::steady_clock::now();
  const std::optional<SavedRun> run = load_saved_run(o.run_dir, err);
  if (!run) return kExitBadInput;
  const std::optional<compare::StudyOptions> so = study_options(o, *run, err);
  if (!so) return kExitBadInput;
  const fs::path dir = o.out_dir.value_or(o.run_dir / "reanalysis");
  const std::optional<OutputDirectory> claim = claim_output_directory(dir, "compare", ClaimMode::fresh, err);
  if (!claim) return kExitBadInput;
  compare::Study study;
  std::vector<Reference> refs;
  try {
    study = compare::analyse(run->ensemble, run->scene.theory, run->scene.pde, *so);
    refs = paper_references(run->scene);
  } catch (const std::exception& ex) {
    fmt::print(err, "silofill compare: the comparison failed: {}\n", ex.what());
    return kExitBadInput;
  }
  std::vector<Headline> heads = headlines(study);
  add_outer_slope_headlines(heads, run->ensemble);
  const std::string command = result_relevant_command_line(o.command_line);
  std::vector<fs::path> figures;
  if (o.plot)
    figures = write_run_figures(dir, run->scene, run->ensemble, study,
                                provenance(*run, o.run_dir, command, study.members), run->params.columns,
                                run->params.particles);
  const std::vector<Target> targets;
  const TargetOutcome targeted;
  const RunRecord record{run->scene, run->params, run->ensemble, study,   heads,
                         refs,       targets,     targeted,      command, figures};
  std::vector<std::string> outputs;
  for (const fs::path& f : figures) outputs.push_back(f.string());
  outputs.push_back((dir / "report.md").string());
  outputs.push_back((dir / "summary.json").string());
  outputs.push_back((dir / "timing.json").string());
  ordered_json summary = run_summary_json(record, outputs);
  summary["reanalysis_of"] = o.run_dir.string();
  compare::write_file_atomically(dir / "report.md", report_of(record, o.run_dir, *so));
  compare::write_file_atomically(dir / "summary.json", summary.dump(2) + "\n");
  ordered_json timing = ordered_json::object();
  add_analysis_timing(timing, study);
  timing["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  compare::write_file_atomically(dir / "timing.json", timing.dump(2) + "\n");
  fmt::print(out, "silofill compare: re-analysis of {} ({} members, no lattice run), {:.2f} s\n",
             o.run_dir.string(), study.members,
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  for (const std::string& f : outputs) fmt::print(out, "  wrote {}\n", f);
  return kExitOk;
}

}  // namespace silofill::study
