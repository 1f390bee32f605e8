// `silofill run`: one scene through the whole pipeline — the lattice ensemble, the comparison fits with the
// bootstrap over members, model selection, the continuum steady state with the fitted parameters — into
// DIR/summary.json, DIR/report.md and the figures (docs/compare.md).
#include "silofill/study/run.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "analysis_timing.hpp"
#include "checkpointed_ensemble.hpp"
#include "member_table.hpp"
#include "pile_exchange_law.hpp"
#include "reanalysis_record.hpp"
#include "run_constancy.hpp"
#include "run_events.hpp"
#include "run_figures.hpp"
#include "run_headlines.hpp"
#include "run_record.hpp"
#include "run_references.hpp"
#include "run_report.hpp"
#include "run_shared.hpp"
#include "run_summary.hpp"
#include "run_support.hpp"
#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/bounded_read.hpp"
#include "silofill/compare/figure_files.hpp"
#include "silofill/compare/study.hpp"
#include "silofill/lattice/ensemble.hpp"
#include "silofill/scene/lattice_checks.hpp"
#include "silofill/study/build_info.hpp"
#include "silofill/study/exit_codes.hpp"
#include "silofill/study/lattice_checkpoint.hpp"
#include "silofill/study/output_directory.hpp"
#include "silofill/study/output_header.hpp"
#include "silofill/study/scene_selection.hpp"
#include "silofill/study/support.hpp"
#include "target_ensemble.hpp"

namespace silofill::study {

using scene::Diagnostic;
using scene::lattice_params_of;
using scene::load_scene_file;
using scene::load_scene_text;
using scene::LoadResult;
using scene::resolved_parameters;
using scene::Scene;

namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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

namespace {

// A run before its ensemble: the scene, its lattice parameters, the claimed output directory (held for the
// run's life) and the targets of a targeted run.
struct RunSetup {
  Scene scene;
  lattice::LatticeParams params;
  fs::path dir;
  std::string command_line;  // result_relevant_command_line
  std::optional<OutputDirectory> claim;
  int threads = 1;
  compare::StudyOptions study_options;
  std::vector<Target> targets;
  std::string scene_text;  // the scene's source text, for DIR/reanalysis.json
};

// The text the scene was loaded from: the compiled-in text, the file's contents or the built-in default.
std::string scene_source_text(const RunOptions& options) {
  if (options.scene_text) return std::string(options.scene_text->first);
  if (options.scene.file)
    return compare::read_file_bounded(*options.scene.file, compare::kMaxTextInputBytes, "scene file");
  return std::string(run_default_scene_text());
}

// A fresh run replaces the re-analysis of the run before it (`silofill compare DIR` writes into
// DIR/reanalysis/ by default), so that no re-analysis of other members stays beside the new run's.
void remove_stale_reanalysis(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir / "reanalysis" / ".silofill" / "compare.json", ec))
    fs::remove_all(dir / "reanalysis", ec);
}

// Nothing, with each problem on err, for bad input.
std::optional<RunSetup> set_up_run(const RunOptions& options, std::ostream& err) {
  std::optional<Scene> loaded_scene = run_scene(options, err);
  if (!loaded_scene) return std::nullopt;
  RunSetup setup;
  setup.scene = *loaded_scene;
  const std::optional<lattice::LatticeParams> params = lattice_params_of(setup.scene, err);
  if (!params) return std::nullopt;
  setup.params = *params;
  try {
    setup.scene_text = scene_source_text(options);
  } catch (const compare::InputError& e) {
    fmt::print(err, "silofill run: {}\n", e.what());
    return std::nullopt;
  }
  setup.dir = run_dir(options, setup.scene);
  setup.command_line = result_relevant_command_line(options.command_line);
  // A reproduce's scene may not have started when it is resumed: then its DIR is claimed afresh.
  std::optional<OutputDirectory> claim =
      claim_output_directory(setup.dir, "run",
                             !options.resume           ? ClaimMode::fresh
                             : options.resume_optional ? ClaimMode::continue_
                                                       : ClaimMode::resume,
                             err);
  if (!claim) return std::nullopt;
  setup.claim.emplace(std::move(*claim));
  if (!options.resume) remove_stale_reanalysis(setup.dir);
  setup.threads =
      options.threads.value_or(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  compare::StudyOptions& so = setup.study_options;
  so.slope_window = setup.scene.lattice.slope_window;
  so.bootstrap_resamples = options.bootstrap;
  so.bootstrap_seed = setup.scene.lattice.seed;
  so.continuum_cost = options.plot;  // the figure is the point of it
  std::optional<std::vector<Target>> targets = run_targets(options.targets, err);
  if (!targets) return std::nullopt;
  setup.targets = std::move(*targets);
  if (!setup.targets.empty() && (options.checkpoint_every > 0 || options.resume)) {
    fmt::print(err,
               "silofill run: --target cannot be combined with --checkpoint-every (a targeted run has no "
               "fixed member count to checkpoint)\n");
    return std::nullopt;
  }
  return setup;
}

struct RunEnsemble {
  lattice::EnsembleProfiles ensemble;
  TargetOutcome targeted;  // a targeted run's rounds (its ensemble moved out)
  double seconds = 0;      // wall time from the start of the run to the end of the ensemble
};

// The members: a fixed number, checkpointed, or rounds until every target is reached (the scene then records
// the members it ended at). Nothing, with `code` set, when the ensemble cannot finish.
std::optional<RunEnsemble> run_ensemble(const RunOptions& options, RunSetup& setup,
                                        std::chrono::steady_clock::time_point start, std::ostream& err,
                                        int& code) {
  RunEnsemble run;
  if (setup.targets.empty()) {
    std::optional<lattice::EnsembleProfiles> ensemble = run_checkpointed_ensemble(
        setup.params, setup.threads,
        {"silofill run", setup.dir, options.resume_file_dir.value_or(setup.dir), options.args,
         options.checkpoint_every, options.resume, options.resume_optional, checkpoint_binding(setup.scene)},
        err, code);
    if (!ensemble) return std::nullopt;
    run.ensemble = std::move(*ensemble);
  } else {
    // Each round's errors are those the run reports: the same analysis and bootstrap, without the
    // continuum overlay, so the final errors are the last round's.
    auto errors = [&](const lattice::EnsembleProfiles& ens) {
      return target_errors(ens, setup.scene, options.bootstrap, setup.targets);
    };
    const StopSignal stop;
    try {
      run.targeted = run_to_target(setup.params, setup.threads, setup.targets, options.members.value_or(8),
                                   options.max_members, errors, &stop.flag(), err);
    } catch (const lattice::Interrupted& stopped) {
      fmt::print(err, "silofill run: {}; a targeted run writes no checkpoint\n", stopped.what());
      code = kExitInterrupted;
      return std::nullopt;
    } catch (const std::exception& ex) {
      fmt::print(err, "silofill run: the comparison failed: {}\n", ex.what());
      code = kExitBadInput;
      return std::nullopt;
    }
    run.ensemble = std::move(run.targeted.ensemble);
    setup.scene.lattice.members =
        run.targeted.rounds.back().members;  // recorded with the resolved parameters
  }
  run.seconds = seconds_since(start);
  return run;
}

struct RunAnalysis {
  compare::Study study;
  std::vector<Headline> heads;
  std::vector<Reference> refs;
};

// The comparison (compare::analyse), its headline numbers and the paper's; nothing, with a message, when
// the comparison or the reference file fails.
std::optional<RunAnalysis> analyse_run(const RunSetup& setup, const lattice::EnsembleProfiles& e,
                                       std::ostream& err) {
  RunAnalysis a;
  try {
    a.study = compare::analyse(e, setup.scene.theory, setup.scene.pde, setup.study_options);
  } catch (const std::exception& ex) {
    fmt::print(err, "silofill run: the comparison failed: {}\n", ex.what());
    return std::nullopt;
  }
  a.heads = headlines(a.study);
  add_outer_slope_headlines(a.heads, e);
  try {
    a.refs = paper_references(setup.scene);
  } catch (const std::exception& ex) {
    fmt::print(err, "silofill run: data/reference/paper-values.toml: {}\n", ex.what());
    return std::nullopt;
  }
  return a;
}

// The header lines of every figure's data and script.
std::vector<std::string> run_provenance(const RunSetup& setup, const compare::Study& st) {
  const Scene& scene = setup.scene;
  std::vector<std::string> provenance = {
      fmt::format("silofill {} ({}): {}", version(), git_describe(), setup.command_line),
      fmt::format("scene '{}' ({}), seed {}, {} members", scene.name, scene.source, scene.lattice.seed,
                  st.members)};
  for (const auto& [k, v] : resolved_parameters(scene)) provenance.push_back(fmt::format("{} = {}", k, v));
  return provenance;
}

// What `silofill compare DIR` needs to analyse the run again without running it (member_table.hpp,
// reanalysis_record.hpp); returns the files written.
std::vector<fs::path> save_for_reanalysis(const RunOptions& options, const RunSetup& setup,
                                          const lattice::EnsembleProfiles& e) {
  ReanalysisRecord r;
  r.scene_text = setup.scene_text;
  r.source = setup.scene.source;
  r.overrides = options.scene.overrides;
  r.members = setup.scene.lattice.members;
  r.seed = setup.scene.lattice.seed;
  r.bootstrap = options.bootstrap;
  r.binding = checkpoint_binding(setup.scene);
  std::vector<fs::path> files = write_member_tables(setup.dir, e);
  write_reanalysis_record(setup.dir, r);
  files.push_back(setup.dir / kReanalysisFile);
  return files;
}

std::vector<std::string> run_outputs(const fs::path& dir, const std::vector<fs::path>& figures,
                                     const std::vector<fs::path>& saved) {
  std::vector<std::string> outputs;
  for (const fs::path& f : figures) outputs.push_back(f.string());
  for (const fs::path& f : saved) outputs.push_back(f.string());
  outputs.push_back((dir / "report.md").string());
  outputs.push_back((dir / "summary.json").string());
  outputs.push_back((dir / "timing.json").string());
  return outputs;
}

// Timings, the one thing that differs between identical runs, are kept out of summary.json. Particle moves
// (mover streaming steps) per wall second of the ensemble, all threads together; for a resumed run only the
// members run since are in the time, so the rate is not comparable.
ordered_json run_timing_json(const RunRecord& run, const RunEnsemble& ens, int threads, bool resumed,
                             double total) {
  lattice::Counters events;
  for (const lattice::MemberProfiles& m : run.ensemble.members) events += m.counters;
  const std::int64_t moves = events.moves;
  const compare::Study& st = run.study;
  ordered_json timing = {{"lattice_seconds", ens.seconds}};
  add_analysis_timing(timing, st);
  timing["wall_seconds"] = total;
  timing["threads"] = threads;
  timing["particle_moves"] = moves;
  timing["moves_per_second"] =
      resumed ? ordered_json(nullptr) : ordered_json(static_cast<double>(moves) / ens.seconds);
  if (!ens.targeted.rounds.empty()) {
    timing["target_rounds"] = ordered_json::array();
    for (const TargetRound& round : ens.targeted.rounds)
      timing["target_rounds"].push_back({{"members", round.members}, {"seconds", round.seconds}});
  }
  return timing;
}

// What reproduce takes from the run: the local r(x) of a mixture and where the summary is.
void fill_outcome(RunOutcome& o, const RunRecord& run, const fs::path& dir) {
  const compare::Study& st = run.study;
  o.scene_name = run.scene.name;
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

void print_run(std::ostream& out, const RunRecord& run, const std::vector<std::string>& outputs,
               double lattice_seconds, double total) {
  const compare::Study& st = run.study;
  fmt::print(out, "silofill run: scene '{}' ({}), {} members x {} particles, seed {}\n", run.scene.name,
             run.scene.source, st.members, run.params.particles, run.scene.lattice.seed);
  for (const Headline& h : run.heads)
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
}

}  // namespace

int run_pipeline_command(const RunOptions& options, std::ostream& out, std::ostream& err) {
  const auto start = std::chrono::steady_clock::now();
  std::optional<RunSetup> setup = set_up_run(options, err);
  if (!setup) return kExitBadInput;
  int code = kExitOk;
  const std::optional<RunEnsemble> ens = run_ensemble(options, *setup, start, err, code);
  if (!ens) return code;
  const std::optional<RunAnalysis> analysis = analyse_run(*setup, ens->ensemble, err);
  if (!analysis) return kExitBadInput;
  const fs::path& dir = setup->dir;
  std::vector<fs::path> figures;
  if (options.plot)
    figures = write_run_figures(dir, setup->scene, ens->ensemble, analysis->study,
                                run_provenance(*setup, analysis->study), setup->params.columns,
                                setup->params.particles);
  const RunRecord run{setup->scene,   setup->params,  ens->ensemble, analysis->study,     analysis->heads,
                      analysis->refs, setup->targets, ens->targeted, setup->command_line, figures};
  const std::vector<fs::path> saved = save_for_reanalysis(options, *setup, ens->ensemble);
  const std::vector<std::string> outputs = run_outputs(dir, figures, saved);
  const ordered_json summary = run_summary_json(run, outputs);
  const double total = seconds_since(start);
  compare::write_file_atomically(dir / "report.md", run_report(run));
  compare::write_file_atomically(dir / "summary.json", summary.dump(2) + "\n");
  compare::write_file_atomically(
      dir / "timing.json", run_timing_json(run, *ens, setup->threads, options.resume, total).dump(2) + "\n");
  if (!setup->targets.empty())
    if (const std::optional<std::string> check = plan_check(dir))
      fmt::print(out, "silofill run: {}\n", *check);
  if (options.outcome) fill_outcome(*options.outcome, run, dir);
  remove_checkpoint(dir);  // complete: nothing left to resume
  print_run(out, run, outputs, ens->seconds, total);
  return kExitOk;
}

}  // namespace silofill::study
