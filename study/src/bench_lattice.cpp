#include "silofill/study/bench_lattice.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

#include "bench_lattice_figure.hpp"
#include "bench_lattice_outputs.hpp"
#include "bench_lattice_results.hpp"
#include "run_shared.hpp"
#include "run_support.hpp"
#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/error_time.hpp"
#include "silofill/compare/plot_profiles.hpp"
#include "silofill/compare/profile_table.hpp"
#include "silofill/scene/lattice_checks.hpp"
#include "silofill/scene/overrides.hpp"
#include "silofill/study/build_info.hpp"
#include "silofill/study/lattice_checkpoint.hpp"
#include "silofill/study/output_directory.hpp"
#include "silofill/study/output_header.hpp"
#include "silofill/study/support.hpp"

namespace silofill::study {

using scene::lattice_params_of;
using scene::layered_overrides;
using scene::Scene;

namespace {

namespace fs = std::filesystem;
using compare::ErrorLaw;
using compare::Measurement;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// "NAME:table.key=value,table.key=value"; the overrides themselves are checked by the scene loader.
std::optional<Systematic> parse_systematic(const std::string& text, std::ostream& err) {
  const std::size_t colon = text.find(':');
  Systematic s;
  if (colon != std::string::npos) s.name = text.substr(0, colon);
  std::string rest = colon == std::string::npos ? "" : text.substr(colon + 1);
  for (std::size_t start = 0; start < rest.size();) {
    const std::size_t comma = std::min(rest.find(',', start), rest.size());
    if (comma > start) s.overrides.push_back(rest.substr(start, comma - start));
    start = comma + 1;
  }
  if (s.name.empty() || s.overrides.empty()) {
    fmt::print(
        err,
        "silofill bench lattice: --systematic '{}': expected NAME:table.key=value[,table.key=value...] "
        "(e.g. 'wider:silo.L=120,lattice.particles=32000')\n",
        text);
    return std::nullopt;
  }
  return s;
}

std::vector<Systematic> default_systematics(const Scene& scene) {
  const lattice::LatticeParams& l = scene.lattice;
  const bool all = l.collisions_on && l.collision_set == lattice::CollisionSet::all;
  return {
      {"finite L",
       {fmt::format("silo.L={}", 2 * scene.theory.L), fmt::format("lattice.particles={}", 4 * l.particles)}},
      {"transient", {fmt::format("lattice.steady_after={}", 2 * l.steady_after)}},
      {"rule variant", {all ? "lattice.collisions=fhp1" : "lattice.collisions=all"}}};
}

class Bench {
 public:
  Bench(const LatticeBenchOptions& o, std::vector<std::string> names, int threads, std::ostream& out)
      : o_(o), names_(std::move(names)), threads_(threads), out_(out) {}

  // The headline numbers of an ensemble; NaN (with a note) where the comparison cannot be made.
  std::vector<Measurement> measure(const lattice::EnsembleProfiles& e, const Scene& scene,
                                   const std::string& what) {
    const auto t0 = Clock::now();
    std::vector<Measurement> m;
    try {
      m = headline_measurements(e, scene, o_.run.bootstrap, names_);
    } catch (const std::exception& ex) {
      notes.push_back(fmt::format("{}: the comparison failed: {}", what, ex.what()));
      m.assign(names_.size(), {kNaN, kNaN});
    }
    analysis_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    return m;
  }

  // Runs `members` members of `scene` from scratch (or continues `control`) and measures them.
  // `before`: the seconds already spent on `control`'s members (a growing ensemble's point costs them too).
  BenchPoint run(const Scene& scene, int members, const std::string& axis, lattice::EnsembleControl& control,
                 double before = 0) {
    lattice::LatticeParams p = *lattice_params_of(scene, out_);  // checked when the scene was loaded
    p.members = members;
    const auto t0 = Clock::now();
    lattice::run_members(p, threads_, control);
    BenchPoint pt{
        axis, members, p.particles, before + std::chrono::duration<double>(Clock::now() - t0).count(), {}};
    std::vector<lattice::MemberProfiles> finished;
    for (const auto& m : control.finished) finished.push_back(*m);
    const lattice::EnsembleProfiles e = lattice::combine_members(p, std::move(finished));
    pt.m = measure(e, scene, fmt::format("{}, {} members x {} particles", axis, members, p.particles));
    std::string line = fmt::format("  {:<13} {:>5} members x {:>8} particles  {:>8.2f} s ", axis, members,
                                   p.particles, pt.seconds);
    for (std::size_t k = 0; k < names_.size(); ++k)
      line += fmt::format("  {} = {:.4g} +- {:.2g}", names_[k], pt.m[k].value, pt.m[k].error);
    fmt::print(out_, "{}\n", line);
    out_.flush();
    return pt;
  }

  std::vector<std::string> notes;
  double analysis_seconds = 0;

 private:
  const LatticeBenchOptions& o_;
  std::vector<std::string> names_;
  int threads_;
  std::ostream& out_;
};

// The member counts of the three series: the user's where given, else the defaults or --quick's.
struct BenchCounts {
  int max_members, length_members, systematic_members;
};

BenchCounts bench_counts(const LatticeBenchOptions& o) {
  return {o.max_members.value_or(o.quick ? 16 : 64), o.length_members.value_or(o.quick ? 4 : 8),
          o.systematic_members.value_or(o.quick ? 4 : 16)};
}

// The scene, its systematics and the scene of each; nothing, with a message on err, for bad input.
struct BenchSetup {
  Scene scene;
  std::vector<Systematic> systematics;
  std::vector<Scene> variants;
};

std::optional<BenchSetup> set_up_bench(const LatticeBenchOptions& o, std::ostream& err) {
  const std::optional<Scene> scene = run_scene(o.run, err);
  if (!scene || !lattice_params_of(*scene, err)) return std::nullopt;
  BenchSetup setup{*scene, {}, {}};
  for (const std::string& text : o.systematics) {
    const std::optional<Systematic> s = parse_systematic(text, err);
    if (!s) return std::nullopt;
    setup.systematics.push_back(*s);
  }
  if (setup.systematics.empty()) setup.systematics = default_systematics(*scene);
  for (const Systematic& s : setup.systematics) {
    RunOptions vo = o.run;
    vo.scene.overrides = layered_overrides(vo.scene.overrides, s.overrides);
    std::optional<Scene> v = run_scene(vo, err);
    if (!v || !lattice_params_of(*v, err)) {
      fmt::print(err,
                 "silofill bench lattice: the systematic '{}' does not give a scene the lattice can run\n",
                 s.name);
      return std::nullopt;
    }
    setup.variants.push_back(*v);
  }
  return setup;
}

// The three series: one ensemble grown 4, 8, ... max_members members, the run lengths, the variants; and
// the base of the shifts. Throws lattice::Interrupted when stopped.
void measure_series(Bench& bench, const std::vector<Scene>& variants, const std::atomic<bool>* stop,
                    BenchResults& r) {
  lattice::EnsembleControl growing;
  growing.stop = stop;
  for (int n = std::min(4, r.max_members);; n = std::min(2 * n, r.max_members)) {
    r.by_members.push_back(
        bench.run(r.scene, n, "members", growing, r.by_members.empty() ? 0.0 : r.by_members.back().seconds));
    if (n == r.max_members) break;
  }
  // The base of the shifts has as many members as each variant: the estimates themselves may depend on
  // the member count (the automatic fit ranges do), and that is not the variant's doing.
  const auto same = std::find_if(r.by_members.begin(), r.by_members.end(),
                                 [&](const BenchPoint& p) { return p.members == r.systematic_members; });
  if (same != r.by_members.end()) {
    r.base = *same;
  } else {
    lattice::EnsembleControl first;
    first.finished.assign(growing.finished.begin(), growing.finished.begin() + r.systematic_members);
    r.base = bench.run(r.scene, r.systematic_members, "base", first);
    r.base.seconds = kNaN;  // not timed: its members were run in the growing ensemble
  }
  for (double f : r.lengths) {
    Scene s = r.scene;
    s.lattice.particles =
        std::max<std::int64_t>(1, std::llround(f * static_cast<double>(r.scene.lattice.particles)));
    lattice::EnsembleControl fresh;
    fresh.stop = stop;
    r.by_length.push_back(bench.run(s, r.length_members, "length", fresh));
  }
  for (std::size_t k = 0; k < variants.size(); ++k) {
    lattice::EnsembleControl fresh;
    fresh.stop = stop;
    r.shifted.push_back(bench.run(variants[k], r.systematic_members, r.systematics[k].name, fresh));
  }
}

// A systematic that changes L shifts r by the theory itself: said in a note.
void note_shifts_of_L(BenchResults& r) {
  for (const Systematic& sv : r.systematics)
    if (r.scene.is_mixture() && std::any_of(sv.overrides.begin(), sv.overrides.end(),
                                            [](const std::string& x) { return x.rfind("silo.L=", 0) == 0; }))
      r.notes.push_back(fmt::format(
          "'{}' changes L, and r depends on L by the theory itself (closure A: r = gamma psi L / Q): its "
          "shift "
          "of r is physics, not an error of the estimate; those of theta_rep and v0 are finite-size effects",
          sv.name));
}

// The laws, and where each systematic shift takes over from the ensemble-size law.
void fit_laws(BenchResults& r) {
  for (std::size_t k = 0; k < r.names.size(); ++k) {
    r.law_members.push_back(compare::fit_error_law(seconds_of(r.by_members), column(r.by_members, k, true),
                                                   members_of(r.by_members)));
    r.law_length.push_back(compare::fit_error_law(seconds_of(r.by_length), column(r.by_length, k, true),
                                                  members_of(r.by_length)));
  }
  r.shifts.assign(r.shifted.size(), {});
  for (std::size_t s = 0; s < r.shifted.size(); ++s)
    for (std::size_t k = 0; k < r.names.size(); ++k)
      r.shifts[s].push_back(compare::systematic_shift(r.base.m[k], r.shifted[s].m[k], r.law_members[k]));
}

const char* const kBenchFiles[] = {"bench-lattice.csv", "systematics.csv", "bench-lattice.png",
                                   "bench-lattice.json"};

void print_bench(std::ostream& out, const BenchResults& r, const fs::path& dir) {
  for (std::size_t k = 0; k < r.names.size(); ++k) {
    fmt::print(out, "  {}: error ~ t^{:.2f} +- {:.2f} (ensemble size), t^{:.2f} +- {:.2f} (run length)\n",
               r.names[k], r.law_members[k].exponent.value, r.law_members[k].exponent.error,
               r.law_length[k].exponent.value, r.law_length[k].exponent.error);
    for (std::size_t s = 0; s < r.shifts.size(); ++s) {
      const compare::SystematicShift& x = r.shifts[s][k];
      fmt::print(out, "    {}: shift {:+.3g} +- {:.2g} ({}); takes over after {}{:.3g} s\n",
                 r.systematics[s].name, x.shift.value, x.shift.error,
                 x.resolved ? "resolved" : "not resolved", x.resolved ? "" : ">= ", x.takeover_seconds);
    }
  }
  for (const std::string& n : r.notes) fmt::print(out, "  note: {}\n", n);
  for (const char* f : kBenchFiles) fmt::print(out, "  wrote {}\n", (dir / f).string());
}

}  // namespace

int lattice_bench_command(const LatticeBenchOptions& options, std::ostream& out, std::ostream& err) {
  for (const auto& [name, value] : {std::pair{"--max-members", options.max_members},
                                    {"--length-members", options.length_members},
                                    {"--systematic-members", options.systematic_members}})
    if (value && *value < 2) {
      fmt::print(err, "silofill bench lattice: {} {}: expected at least 2 members\n", name, *value);
      return kExitBadInput;
    }
  const BenchCounts counts = bench_counts(options);
  const LatticeBenchOptions& o = options;
  if (counts.systematic_members > counts.max_members) {
    fmt::print(err, "silofill bench lattice: --systematic-members {}: expected at most --max-members ({})\n",
               counts.systematic_members, counts.max_members);
    return kExitBadInput;
  }
  std::optional<BenchSetup> setup = set_up_bench(o, err);
  if (!setup) return kExitBadInput;
  BenchResults r;
  r.scene = setup->scene;
  r.systematics = setup->systematics;
  r.max_members = counts.max_members, r.length_members = counts.length_members;
  r.systematic_members = counts.systematic_members;
  r.lengths = o.quick ? std::vector<double>{1, 2} : std::vector<double>{0.5, 1, 2, 4};
  r.names = {"theta_rep_deg", "v0"};
  if (r.scene.is_mixture()) r.names.insert(r.names.begin(), "r");
  r.threads = o.run.threads.value_or(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  const fs::path dir = o.run.out_dir.value_or(fs::path("out") / "bench-lattice");
  const auto claim = claim_output_directory(dir, "bench lattice", ClaimMode::fresh, err);
  if (!claim) return kExitBadInput;

  fmt::print(out, "silofill bench lattice: scene '{}', {} threads\n", r.scene.name, r.threads);
  const StopSignal stop;
  Bench bench(o, r.names, r.threads, out);
  try {
    measure_series(bench, setup->variants, &stop.flag(), r);
  } catch (const lattice::Interrupted& stopped) {
    fmt::print(err, "silofill bench lattice: {}; nothing written\n", stopped.what());
    return kExitInterrupted;
  }
  r.notes = bench.notes;
  r.analysis_seconds = bench.analysis_seconds;
  note_shifts_of_L(r);
  fit_laws(r);

  const std::vector<std::string> header = scene_header_lines(r.scene, o.run.command_line);
  try {
    fs::create_directories(dir);
    compare::write_csv(dir / "bench-lattice.csv", bench_points_table(r, header, o.run.bootstrap));
    compare::write_csv(dir / "systematics.csv", bench_systematics_table(r, header));
    compare::plot_png(dir / "bench-lattice.png", bench_lattice_figure(r));
    compare::write_file_atomically(dir / "bench-lattice.json",
                                   bench_lattice_json(r, o.run.command_line, o.run.bootstrap).dump(2) + "\n");
  } catch (const std::exception& ex) {
    fmt::print(err, "silofill bench lattice: {}\n", ex.what());
    return kExitFailure;
  }
  print_bench(out, r, dir);
  return kExitOk;
}

}  // namespace silofill::study
