// `silofill sweep SWEEP.toml --out DIR` (issue 9): every point of the grid through `silofill run` into
// DIR/pNNNN/ with a status file, restartable (a point whose status is "done" is not run again), on one
// process or over MPI ranks that each take the next free point (processes.hpp); then, on rank 0,
// DIR/summary.csv (one row per point: the axes and the headline numbers), DIR/sweep.png and
// DIR/report.md. DIR/sweep.json records the grid, so that a restart in another sweep's DIR is refused.
#include "command_sweep.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "command_run.hpp"
#include "command_support.hpp"
#include "lattice_setup.hpp"
#include "silofill/app/output_header.hpp"
#include "silofill/app/processes.hpp"
#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/plot_profiles.hpp"
#include "silofill/compare/profile_table.hpp"
#include "sweep_spec.hpp"

namespace silofill::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The headline numbers of summary.json collected per point.
const std::vector<std::string> kQuantities{"r", "theta_rep_deg", "theta_outer_slope_deg", "gamma", "v0", "a"};

fs::path point_dir(const fs::path& dir, int index) { return dir / fmt::format("p{:04d}", index); }

bool point_done(const fs::path& dir, int index) {
  const auto status = read_json_file(point_dir(dir, index) / "status.json");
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
      at.line = sweep_line_of_override(spec, d.line);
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

struct Collected {
  std::vector<int> index;
  std::vector<std::string> status;
  std::map<std::string, std::vector<double>> values;  // quantity and quantity_err
};

Collected collect(const fs::path& dir, const std::vector<SweepPoint>& points) {
  Collected c;
  for (const SweepPoint& p : points) {
    c.index.push_back(p.index);
    const auto status = read_json_file(point_dir(dir, p.index) / "status.json");
    c.status.push_back(status ? status->value("status", "missing") : "missing");
    const auto summary =
        c.status.back() == "done" ? read_json_file(point_dir(dir, p.index) / "summary.json") : std::nullopt;
    auto number = [&](const std::string& key) {
      return summary && summary->contains(key) && (*summary)[key].is_number() ? (*summary)[key].get<double>()
                                                                              : kNaN;
    };
    for (const std::string& q : kQuantities)
      for (const std::string& key : {q, q + "_err"}) c.values[key].push_back(number(key));
    // Closure A's r = gamma psi L / Q from the point's own fitted gamma (R proportional to x) and its scene's
    // psi, L and Q: a prediction of r independent of r's own fit. And where r(x) is constant: the r range
    // as a fraction of L (the theory's domain of validity on this point).
    auto parameter = [&](const std::string& key) {
      if (!summary || !summary->contains("parameters") || !(*summary)["parameters"].contains(key))
        return kNaN;
      try {
        return std::stod((*summary)["parameters"][key].get<std::string>());
      } catch (const std::exception&) {
        return kNaN;
      }
    };
    const double scale = (parameter("mixture.theta_up") - parameter("mixture.theta_dn")) *
                         parameter("silo.L") / parameter("silo.Q");
    c.values["r_closure_A"].push_back(number("gamma") * scale);
    c.values["r_closure_A_err"].push_back(number("gamma_err") * scale);
    double lo = kNaN, hi = kNaN;
    if (summary && summary->contains("r_range") && (*summary)["r_range"].is_array() &&
        (*summary)["r_range"].size() == 2 && (*summary)["r_range"][0].is_number()) {
      lo = (*summary)["r_range"][0].get<double>();
      hi = (*summary)["r_range"][1].get<double>();
    }
    c.values["r_range_lo"].push_back(lo);
    c.values["r_range_hi"].push_back(hi);
    c.values["r_range_fraction"].push_back((hi - lo) / parameter("silo.L"));
  }
  return c;
}

void write_outputs(const SweepOptions& o, const SweepSpec& spec, const std::vector<SweepPoint>& points,
                   std::ostream& out) {
  const Collected c = collect(o.out_dir, points);
  compare::ProfileTable t;
  t.comments = provenance_lines(result_relevant_command_line(o.command_line));
  t.comments.push_back(fmt::format("sweep '{}' ({}): {} points; scene {}; set {}; bootstrap {}", spec.name,
                                   spec.file.string(), points.size(),
                                   spec.scene ? spec.scene->string() : "<run default: mixture-small>",
                                   fmt::join(spec.set, " "), spec.bootstrap));
  t.comments.push_back(
      "one row per point (DIR/pNNNN/): the swept values and the headline numbers of its "
      "summary.json; NaN where the point failed or the number is undefined");
  std::vector<double> index(c.index.begin(), c.index.end());
  t.add_column("point", index);
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    std::vector<double> v;
    for (const SweepPoint& p : points) v.push_back(spec.axes[a].numbers[static_cast<std::size_t>(p.at[a])]);
    t.add_column(spec.axes[a].key(), v);
  }
  for (const std::string& q : kQuantities) {
    t.add_column(q, c.values.at(q));
    t.add_column(q + "_err", c.values.at(q + "_err"));
  }
  for (const char* q : {"r_closure_A", "r_closure_A_err", "r_range_lo", "r_range_hi", "r_range_fraction"})
    t.add_column(q, c.values.at(q));
  t.add_text_column("status", c.status);
  compare::write_csv(o.out_dir / "summary.csv", t);

  // sweep.png: each quantity against the first axis, one line per combination of the others.
  const SweepAxis& first = spec.axes.front();
  const bool numeric =
      std::none_of(first.numbers.begin(), first.numbers.end(), [](double v) { return std::isnan(v); });
  compare::Figure fig;
  fig.title = fmt::format("silofill sweep '{}': against {}", spec.name, first.key());
  fig.columns = 3;
  fig.width = 1800;
  fig.height = 1300;
  std::vector<std::string> panels = kQuantities;
  panels.insert(panels.begin() + 1, {"r_closure_A", "r_range_fraction"});
  for (const std::string& q : panels) {
    compare::Panel panel{q, numeric ? first.key() : first.key() + " (value index)", q, {}};
    panel.key = "outside bottom";
    std::map<std::string, std::size_t> series;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const SweepPoint& p = points[k];
      std::string rest;
      for (std::size_t a = 1; a < spec.axes.size(); ++a)
        rest += fmt::format("{}{}", a > 1 ? ", " : "", spec.axes[a].label(static_cast<std::size_t>(p.at[a])));
      if (!series.count(rest)) {
        series[rest] = panel.series.size();
        panel.series.push_back({rest.empty() ? q : rest, {}, {}, "linespoints pt 7 lw 2"});
      }
      compare::Series& s = panel.series[series[rest]];
      const auto i0 = static_cast<std::size_t>(p.at[0]);
      s.x.push_back(numeric ? first.numbers[i0] : static_cast<double>(i0));
      s.y.push_back(c.values.at(q)[k]);
    }
    fig.panels.push_back(panel);
  }
  compare::plot_png(o.out_dir / "sweep.png", fig);

  std::string md = fmt::format(
      "# silofill sweep '{}'\n\n{}\n\n- command: `{}`\n- sweep file: {}\n- points: {}\n\n", spec.name,
      spec.description, result_relevant_command_line(o.command_line), spec.file.string(), points.size());
  md += "![sweep](sweep.png)\n\n| point |";
  for (const SweepAxis& a : spec.axes) md += fmt::format(" {} |", fmt::join(a.keys, ", "));
  md += " status | r | r of closure A (γψL/Q) | r range / L | theta_rep (deg) | v0 |\n|---|";
  for (std::size_t a = 0; a < spec.axes.size(); ++a) md += "---|";
  md += "---|---|---|---|---|---|\n";
  auto pm = [&](const std::string& q, std::size_t k, int digits) {
    const double v = c.values.at(q)[k], e = c.values.at(q + "_err")[k];
    if (!std::isfinite(v)) return std::string("—");
    return std::isfinite(e) ? fmt::format("{:.{}f} ± {:.{}f}", v, digits, e, digits)
                            : fmt::format("{:.{}f}", v, digits);
  };
  for (std::size_t k = 0; k < points.size(); ++k) {
    md += fmt::format("| [p{:04d}](p{:04d}/report.md) |", points[k].index, points[k].index);
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      md += fmt::format(" {} |",
                        fmt::join(spec.axes[a].values[static_cast<std::size_t>(points[k].at[a])], ", "));
    const double frac = c.values.at("r_range_fraction")[k];
    md += fmt::format(" {} | {} | {} | {} | {} | {} |\n", c.status[k], pm("r", k, 3), pm("r_closure_A", k, 3),
                      std::isfinite(frac) ? fmt::format("{:.2f}", frac) : "—", pm("theta_rep_deg", k, 1),
                      pm("v0", k, 3));
  }
  compare::write_file_atomically(o.out_dir / "report.md", md);
  for (const char* f : {"summary.csv", "sweep.png", "report.md"})
    fmt::print(out, "  wrote {}\n", (o.out_dir / f).string());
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
  std::vector<int> todo;
  for (const SweepPoint& p : points)
    if (!point_done(o.out_dir, p.index)) todo.push_back(p.index);
  barrier();  // every rank has read the statuses before any point writes one
  if (procs.root()) {
    fs::create_directories(o.out_dir);
    ordered_json j;
    j["sweep"] = {{"name", spec->name}, {"file", spec->file.string()}, {"description", spec->description}};
    j["command"] = o.command_line;
    j["grid"] = grid;
    compare::write_file_atomically(o.out_dir / "sweep.json", j.dump(2) + "\n");
    fmt::print(out, "silofill sweep '{}': {} points, {} done before, {} to run on {} process{}\n", spec->name,
               points.size(), points.size() - todo.size(), todo.size(), procs.size,
               procs.size > 1 ? "es" : "");
  }
  barrier();

  bool failed = false;
  {
    SharedCounter counter;
    for (int k = counter.next(); k < static_cast<int>(todo.size()); k = counter.next()) {
      const SweepPoint& p = points[static_cast<std::size_t>(todo[static_cast<std::size_t>(k)])];
      const fs::path pd = point_dir(o.out_dir, p.index);
      fs::create_directories(pd);
      RunOptions run;
      run.scene.file = spec->scene;
      run.scene.overrides = p.overrides;
      run.out_dir = pd;
      run.threads = o.threads;
      run.bootstrap = spec->bootstrap;
      run.plot = o.point_plots;
      run.command_line = fmt::format("{} [point {}: {}]", o.command_line, p.index, p.label);
      const auto t0 = std::chrono::steady_clock::now();
      std::ostringstream log_out, log_err;
      int code = kExitFailure;
      {
        const LocalScope local;  // this rank runs the point's ensemble alone
        try {
          code = run_pipeline_command(run, log_out, log_err);
        } catch (const std::exception& ex) {
          log_err << "silofill sweep: " << ex.what() << "\n";
        }
      }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      compare::write_file_atomically(pd / "log.txt", log_out.str() + log_err.str());
      const bool done = code == kExitOk;
      failed = failed || !done;
      const ordered_json status = {{"status", done ? "done" : "failed"},
                                   {"exit_code", code},
                                   {"point", p.label},
                                   {"seconds", seconds},
                                   {"rank", procs.rank}};
      compare::write_file_atomically(pd / "status.json", status.dump(2) + "\n");
      fmt::print(err, "silofill sweep: point {} ({}): {} in {:.1f} s on rank {}\n", p.index, p.label,
                 done ? "done" : fmt::format("FAILED (exit {}; {})", code, (pd / "log.txt").string()),
                 seconds, procs.rank);
    }
  }
  barrier();
  if (!procs.root()) return failed ? kExitFailure : kExitOk;
  try {
    write_outputs(o, *spec, points, out);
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

}  // namespace silofill::app
