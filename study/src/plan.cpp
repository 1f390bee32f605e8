// `silofill plan`: how many members and how much time `silofill run --target ...` will need, from a short
// pilot, without running the ensemble; and how far the previous plan was off (issue 7).
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "run_shared.hpp"
#include "run_support.hpp"
#include "silofill/compare/atomic_file.hpp"
#include "silofill/scene/lattice_checks.hpp"
#include "silofill/study/build_info.hpp"
#include "silofill/study/lattice_checkpoint.hpp"
#include "silofill/study/output_directory.hpp"
#include "silofill/study/run.hpp"
#include "silofill/study/support.hpp"

namespace silofill::study {

using scene::lattice_params_of;
using scene::Scene;

namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

struct Prediction {
  std::vector<int> rounds;  // member counts of the targeted run's rounds
  double lattice_seconds = 0, analysis_seconds = 0;
  bool reachable = true;
};

// The rounds a targeted run will take if every error falls as 1/sqrt(n) from the pilot's, and their cost:
// lattice time per new member, analysis time proportional to the members analysed (the bootstrap
// dominates it), and the final analysis (with the continuum, about one more).
Prediction predict(int pilot, const std::vector<double>& pilot_errors, const std::vector<Target>& targets,
                   int max_members, double member_seconds, double analysis_per_member) {
  Prediction p;
  int n = pilot;
  p.rounds.push_back(n);
  p.lattice_seconds = member_seconds * n;
  p.analysis_seconds = analysis_per_member * n;
  for (;;) {
    bool reached = true;
    int next = n;
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const double se = pilot_errors[k] * std::sqrt(static_cast<double>(pilot) / n);
      if (!(std::isfinite(se) && se <= targets[k].value)) {
        reached = false;
        next = std::max(next, next_member_count(n, se, targets[k].value, max_members));
      }
    }
    if (reached) break;
    if (n >= max_members) {
      p.reachable = false;
      break;
    }
    p.lattice_seconds += member_seconds * (next - n);
    p.analysis_seconds += analysis_per_member * next;
    n = next;
    p.rounds.push_back(n);
  }
  p.analysis_seconds += analysis_per_member * n;  // the final analysis
  return p;
}

}  // namespace

std::optional<std::string> plan_check(const fs::path& dir) {
  const fs::path plan_file = dir / "plan.json", summary_file = dir / "summary.json";
  std::error_code ec;
  if (!fs::exists(plan_file, ec) || !fs::exists(summary_file, ec)) return std::nullopt;
  if (fs::last_write_time(summary_file, ec) < fs::last_write_time(plan_file, ec)) return std::nullopt;
  const auto plan = read_json_file(plan_file), summary = read_json_file(summary_file),
             timing = read_json_file(dir / "timing.json");
  if (!plan || !summary || !timing || !summary->contains("target")) return std::nullopt;
  const int predicted = (*plan)["predicted"].value("members", 0), actual = summary->value("members", 0);
  const double predicted_s = (*plan)["predicted"].value("wall_seconds", 0.0),
               actual_s = timing->value("wall_seconds", 0.0);
  if (predicted <= 0 || actual <= 0 || !(predicted_s > 0) || !(actual_s > 0)) return std::nullopt;
  return fmt::format(
      "the plan predicted {} members in {:.1f} s; the targeted run took {} members in {:.1f} s (members "
      "{:+.0f} %, time {:+.0f} %)",
      predicted, predicted_s, actual, actual_s, 100.0 * (actual - predicted) / predicted,
      100.0 * (actual_s - predicted_s) / predicted_s);
}

namespace {

// What the pilot measured: its standard errors and the seconds it took.
struct Pilot {
  std::vector<double> errors;  // one per target
  double lattice_seconds = 0, analysis_seconds = 0;
};

ordered_json plan_json(const PlanOptions& options, const Scene& scene, int threads,
                       const std::vector<Target>& targets, const Pilot& pilot, const Prediction& p) {
  const std::vector<double>& errors = pilot.errors;
  const double lattice_seconds = pilot.lattice_seconds, analysis_seconds = pilot.analysis_seconds;
  const double wall = p.lattice_seconds + p.analysis_seconds;
  ordered_json j;
  j["silofill"] = {{"version", version()}, {"git", git_describe()}, {"command", options.run.command_line}};
  j["scene"] = {{"name", scene.name}, {"source", scene.source}};
  j["threads"] = threads;
  j["targets"] = ordered_json::object();
  for (const Target& t : targets) j["targets"][t.quantity + "_err"] = t.value;
  ordered_json pe = ordered_json::object();
  for (std::size_t k = 0; k < targets.size(); ++k)
    pe[targets[k].quantity + "_err"] =
        std::isfinite(errors[k]) ? ordered_json(errors[k]) : ordered_json(nullptr);
  j["pilot"] = {{"members", options.pilot},
                {"errors", pe},
                {"lattice_seconds", lattice_seconds},
                {"analysis_seconds", analysis_seconds}};
  j["predicted"] = {{"members", p.rounds.back()},
                    {"rounds", p.rounds},
                    {"reachable", p.reachable},
                    {"lattice_seconds", p.lattice_seconds},
                    {"analysis_seconds", p.analysis_seconds},
                    {"wall_seconds", wall}};
  j["law"] = "standard error ~ 1/sqrt(members), from the pilot's; the run's rounds as in target_ensemble.hpp";
  return j;
}

void print_plan(std::ostream& out, const PlanOptions& options, const Scene& scene, int threads,
                const std::vector<Target>& targets, const Pilot& pilot, const Prediction& p) {
  const std::vector<double>& errors = pilot.errors;
  const double lattice_seconds = pilot.lattice_seconds, analysis_seconds = pilot.analysis_seconds;
  const double wall = p.lattice_seconds + p.analysis_seconds;
  fmt::print(
      out,
      "silofill plan: scene '{}', pilot of {} members ({:.1f} s lattice, {:.1f} s analysis, {} threads)\n",
      scene.name, options.pilot, lattice_seconds, analysis_seconds, threads);
  for (std::size_t k = 0; k < targets.size(); ++k)
    fmt::print(out, "  {}_err = {:.3g} on the pilot (target {:.3g})\n", targets[k].quantity, errors[k],
               targets[k].value);
  if (p.reachable)
    fmt::print(out,
               "  predicted: {} members in {} rounds, about {:.0f} s ({:.0f} s lattice, {:.0f} s analysis)\n",
               p.rounds.back(), p.rounds.size(), wall, p.lattice_seconds, p.analysis_seconds);
  else
    fmt::print(out, "  predicted: not reachable within --max-members {} ({:.0f} s for that many)\n",
               options.run.max_members, wall);
}

}  // namespace

int plan_command(const PlanOptions& options, std::ostream& out, std::ostream& err) {
  const std::optional<Scene> scene = run_scene(options.run, err);
  if (!scene) return kExitBadInput;
  std::optional<lattice::LatticeParams> params = lattice_params_of(*scene, err);
  if (!params) return kExitBadInput;
  const std::optional<std::vector<Target>> targets = run_targets(options.run.targets, err);
  if (!targets) return kExitBadInput;
  if (targets->empty()) {
    fmt::print(err, "silofill plan: --target NAME_err=VALUE is required (e.g. --target r_err=0.01)\n");
    return kExitBadInput;
  }
  if (options.pilot < 2 || options.pilot > options.run.max_members) {
    fmt::print(err, "silofill plan: --pilot {}: expected 2 to --max-members ({})\n", options.pilot,
               options.run.max_members);
    return kExitBadInput;
  }
  const fs::path dir = run_dir(options.run, *scene);
  const int threads =
      options.run.threads.value_or(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  if (const std::optional<std::string> last = plan_check(dir))
    fmt::print(out, "silofill plan: last time {}\n", *last);
  // Claimed after reading the last plan, which the claim removes (this plan replaces it).
  const auto claim = claim_output_directory(dir, "plan", ClaimMode::fresh, err);
  if (!claim) return kExitBadInput;

  const StopSignal stop;
  lattice::EnsembleControl control;
  control.stop = &stop.flag();
  params->members = options.pilot;
  const auto t0 = Clock::now();
  Progress progress("silofill plan: pilot");
  try {
    lattice::run_members(*params, threads, control, std::ref(progress));
  } catch (const lattice::Interrupted& stopped) {
    fmt::print(err, "silofill plan: {}\n", stopped.what());
    return kExitInterrupted;
  }
  std::vector<lattice::MemberProfiles> members;
  for (auto& m : control.finished) members.push_back(std::move(*m));
  const lattice::EnsembleProfiles pilot = lattice::combine_members(*params, std::move(members));
  const double lattice_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto t1 = Clock::now();
  std::vector<double> errors;
  try {
    errors = target_errors(pilot, *scene, options.run.bootstrap, *targets);
  } catch (const std::exception& ex) {
    fmt::print(err, "silofill plan: the comparison failed on the pilot: {}\n", ex.what());
    return kExitBadInput;
  }
  const double analysis_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
  const Prediction p = predict(options.pilot, errors, *targets, options.run.max_members,
                               lattice_seconds / options.pilot, analysis_seconds / options.pilot);
  const Pilot measured{errors, lattice_seconds, analysis_seconds};
  fs::create_directories(dir);
  compare::write_file_atomically(dir / "plan.json",
                                 plan_json(options, *scene, threads, *targets, measured, p).dump(2) + "\n");
  print_plan(out, options, *scene, threads, *targets, measured, p);
  fmt::print(out, "  wrote {}\n", (dir / "plan.json").string());
  return kExitOk;
}

}  // namespace silofill::study
