// `silofill sweep SWEEP.toml --out DIR` (issue 9): every point of the grid through `silofill run` into
// DIR/pNNNN/ with a status file, restartable (a point whose status is "done" is not run again), on one
// process or over MPI ranks that each take the next free point (processes.hpp); then, on rank 0, the
// products of sweep_results.hpp (summary.csv, the plots, report.md). DIR/sweep.json records the grid, so
// that a restart in another sweep's DIR is refused.
#include "silofill/study/sweep.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "run_support.hpp"
#include "silofill/compare/atomic_file.hpp"
#include "silofill/scene/lattice_checks.hpp"
#include "silofill/study/lattice_checkpoint.hpp"
#include "silofill/study/output_directory.hpp"
#include "silofill/study/output_header.hpp"
#include "silofill/study/processes.hpp"
#include "silofill/study/run.hpp"
#include "silofill/study/support.hpp"
#include "sweep_results.hpp"
#include "sweep_spec.hpp"

namespace silofill::study {

using scene::Diagnostic;
using scene::lattice_params_of;
using scene::load_scene_file;
using scene::load_scene_text;
using scene::LoadResult;

namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

bool point_done(const fs::path& dir, int index) {
  const auto status = read_json_file(sweep_point_dir(dir, index) / "status.json");
  return status && status->value("status", "") == "done";
}

// Every point's scene must load and suit the lattice before anything runs; problems of the sweep's own
// overrides are reported at their line in the sweep file.
bool check_points(const SweepSpec& spec, const std::vector<SweepPoint>& points, std::ostream& err) {
  std::set<std::string> reported;
  for (const SweepPoint& p : points) {
    const LoadResult loaded =
        spec.scene
            ? load_scene_file(*spec.scene, p.overrides)
            : load_scene_text(run_default_scene_text(), "<built-in run default: mixture-small>", p.overrides);
    std::vector<std::string> lines;
    for (const Diagnostic& d : loaded.problems) {
      if (d.file != "--set") {
        lines.push_back(d.format());
        continue;
      }
      Diagnostic at = d;
      at.file = spec.file.string();
      at.line = p.line_of_override(d.line);
      at.column = 1;
      lines.push_back(at.format() + " [point " + std::to_string(p.index) + ": " + p.label + "]");
    }
    if (loaded.scene) {
      std::ostringstream problems;
      if (!lattice_params_of(*loaded.scene, problems)) {
        std::istringstream in(problems.str());
        for (std::string line; std::getline(in, line);)
          lines.push_back(line + " [point " + std::to_string(p.index) + ": " + p.label + "]");
      }
    }
    for (const std::string& l : lines)
      if (reported.insert(l).second) fmt::print(err, "{}\n", l);
  }
  return reported.empty();
}

ordered_json grid_json(const SweepSpec& spec, const std::vector<SweepPoint>& points) {
  ordered_json g;
  g["scene"] = spec.scene ? spec.scene->lexically_normal().string() : std::string("<run default>");
  g["set"] = spec.set;
  g["bootstrap"] = spec.bootstrap;
  g["points"] = ordered_json::array();
  for (const SweepPoint& p : points) g["points"].push_back(p.label);
  return g;
}

// Runs one point into DIR/pNNNN/ with this rank alone, and writes its log.txt and status.json.
struct PointRun {
  int code = kExitFailure;
  double seconds = 0;
  bool done = false, stopped = false;
};

PointRun run_point(const SweepOptions& o, const SweepSpec& spec, const SweepPoint& p, const StopSignal& stop,
                   const Processes& procs) {
  const fs::path pd = sweep_point_dir(o.out_dir, p.index);
  fs::create_directories(pd);
  RunOptions run;
  run.scene.file = spec.scene;
  run.scene.overrides = p.overrides;
  run.out_dir = pd;
  run.threads = o.threads;
  run.bootstrap = spec.bootstrap;
  run.plot = o.point_plots;
  run.command_line = fmt::format("{} [point {}: {}]", o.command_line, p.index, p.label);
  const auto t0 = std::chrono::steady_clock::now();
  std::ostringstream log_out, log_err;
  PointRun r;
  {
    const LocalScope local;  // this rank runs the point's ensemble alone
    try {
      r.code = run_pipeline_command(run, log_out, log_err);
    } catch (const std::exception& ex) {
      log_err << "silofill sweep: " << ex.what() << "\n";
    }
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  compare::write_file_atomically(pd / "log.txt", log_out.str() + log_err.str());
  r.done = r.code == kExitOk;
  r.stopped = r.code == kExitInterrupted && stop.flag().load();
  const ordered_json status = {{"status", r.done      ? "done"
                                          : r.stopped ? "interrupted"
                                                      : "failed"},
                               {"exit_code", r.code},
                               {"point", p.label},
                               {"seconds", r.seconds},
                               {"rank", procs.rank}};
  compare::write_file_atomically(pd / "status.json", status.dump(2) + "\n");
  return r;
}

// DIR/sweep.json (rank 0): the sweep, its command and its grid. False, with a message, if it cannot be
// written.
bool write_sweep_json(const SweepOptions& o, const SweepSpec& spec, const ordered_json& grid,
                      std::ostream& err) {
  try {
    fs::create_directories(o.out_dir);
    ordered_json j;
    j["sweep"] = {{"name", spec.name}, {"file", spec.file.string()}, {"description", spec.description}};
    j["command"] = o.command_line;
    j["grid"] = grid;
    compare::write_file_atomically(o.out_dir / "sweep.json", j.dump(2) + "\n");
    return true;
  } catch (const std::exception& ex) {
    fmt::print(err, "silofill sweep: {}\n", ex.what());
    return false;
  }
}

// The points left to this sweep, shared among the ranks as they come free. SIGINT/SIGTERM: the running
// point is abandoned (its lattice within a few thousand steps), no new one starts (issue 17 item 5).
// Sets failed and interrupted; every rank returns from here, none leaves early.
void run_points(const SweepOptions& o, const SweepSpec& spec, const std::vector<SweepPoint>& points,
                const std::vector<int>& todo, const StopSignal& stop, const Processes& procs, bool& failed,
                bool& interrupted, std::ostream& err) {
  const auto loop_start = std::chrono::steady_clock::now();
  int ran_here = 0;
  SharedCounter counter;
  for (int k = counter.next(); k < static_cast<int>(todo.size()) && !stop.flag().load(); k = counter.next())
    try {
      const SweepPoint& p = points[static_cast<std::size_t>(todo[static_cast<std::size_t>(k)])];
      const PointRun r = run_point(o, spec, p, stop, procs);
      failed = failed || (!r.done && !r.stopped);
      interrupted = interrupted || r.stopped;
      ++ran_here;
      // The estimate: this rank's mean time per point, over the points left, shared by every rank.
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
      const int left = static_cast<int>(todo.size()) - k - 1;
      fmt::print(err, "silofill sweep: point {} ({}): {} in {:.1f} s on rank {}; {} left, about {:.0f} s\n",
                 p.index, p.label,
                 r.done      ? "done"
                 : r.stopped ? "interrupted"
                             : fmt::format("FAILED (exit {}; {})", r.code,
                                           (sweep_point_dir(o.out_dir, p.index) / "log.txt").string()),
                 r.seconds, procs.rank, left, elapsed / ran_here * left / procs.size);
    } catch (const std::exception& ex) {  // the point's directory, log or status could not be written
      fmt::print(err, "silofill sweep: point {}: {} (rank {})\n", todo[static_cast<std::size_t>(k)],
                 ex.what(), procs.rank);
      failed = true;
    }
}

// Rank 0, every point run: the sweep's tables, figures and report; a failure if any point is not done.
int finish_sweep(const SweepOptions& o, const SweepSpec& spec, const std::vector<SweepPoint>& points,
                 std::ostream& out, std::ostream& err) {
  try {
    write_sweep_products(o.out_dir, o.command_line, spec, points, out);
  } catch (const std::exception& ex) {
    fmt::print(err, "silofill sweep: {}\n", ex.what());
    return kExitFailure;
  }
  int missing = 0;
  for (const SweepPoint& p : points) missing += !point_done(o.out_dir, p.index);
  if (missing > 0) {
    fmt::print(err, "silofill sweep: {} of {} points not done; run the same command again to retry them\n",
               missing, points.size());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

int sweep_command(const SweepOptions& o, std::ostream& out, std::ostream& err) {
  const Processes procs = processes();
  std::vector<Diagnostic> problems;
  const std::optional<SweepSpec> spec = load_sweep(o.file, problems);
  if (!spec) {
    if (procs.root())
      for (const Diagnostic& d : problems) fmt::print(err, "{}\n", d.format());
    return kExitBadInput;
  }
  const std::vector<SweepPoint> points = sweep_points(*spec);
  std::ostringstream elsewhere;  // the other ranks find the same problems; rank 0 tells them
  if (!check_points(*spec, points, procs.root() ? err : elsewhere)) return kExitBadInput;

  // The grid is the sweep's identity: a DIR that holds another one is refused.
  const ordered_json grid = grid_json(*spec, points);
  const auto existing = read_json_file(o.out_dir / "sweep.json");
  if (existing && existing->value("grid", ordered_json()) != grid) {
    if (procs.root())
      fmt::print(
          err,
          "silofill sweep: {} holds another sweep (its sweep.json has another scene, set, bootstrap or "
          "grid); use another --out\n",
          o.out_dir.string());
    return kExitBadInput;
  }
  // One sweep per DIR at a time, and no other command's outputs in it; a rerun continues
  // (output_directory.hpp). Under MPI a refusal on rank 0 would leave the other ranks at the barrier below,
  // so there the grid check above is the guard.
  const std::optional<OutputDirectory> claim =
      procs.size == 1 ? claim_output_directory(o.out_dir, "sweep", ClaimMode::continue_, err) : std::nullopt;
  if (procs.size == 1 && !claim) return kExitBadInput;
  std::vector<int> todo;
  for (const SweepPoint& p : points)
    if (!point_done(o.out_dir, p.index)) todo.push_back(p.index);
  barrier();  // every rank has read the statuses before any point writes one
  // From here on no rank may leave early: an error is reported and counted, and every rank still reaches
  // every barrier (a rank that returned would leave the others waiting there for ever).
  bool failed = false;
  if (procs.root()) {
    failed = !write_sweep_json(o, *spec, grid, err);
    fmt::print(out, "silofill sweep '{}': {} points, {} done before, {} to run on {} process{}\n", spec->name,
               points.size(), points.size() - todo.size(), todo.size(), procs.size,
               procs.size > 1 ? "es" : "");
  }
  barrier();
  // The sweep ends with exit 130 when interrupted; the same command again continues.
  const StopSignal stop;
  bool interrupted = false;
  run_points(o, *spec, points, todo, stop, procs, failed, interrupted, err);
  barrier();
  if (stop.flag().load() || interrupted) {
    if (procs.root())
      fmt::print(
          err,
          "silofill sweep: interrupted; run the same command again to continue with the points not done\n");
    return kExitInterrupted;
  }
  if (!procs.root()) return failed ? kExitFailure : kExitOk;
  return finish_sweep(o, *spec, points, out, err);
}

}  // namespace silofill::study
