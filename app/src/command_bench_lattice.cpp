#include "command_bench_lattice.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

#include "command_support.hpp"
#include "output_directory.hpp"
#include "run_support.hpp"
#include "silofill/app/build_info.hpp"
#include "silofill/app/lattice_checkpoint.hpp"
#include "silofill/app/output_header.hpp"
#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/error_time.hpp"
#include "silofill/compare/plot_profiles.hpp"
#include "silofill/compare/profile_table.hpp"
#include "silofill/scene/lattice_checks.hpp"
#include "silofill/scene/overrides.hpp"

namespace silofill::app {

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

struct Systematic {
  std::string name;
  std::vector<std::string> overrides;  // --set texts
};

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

struct Point {
  std::string axis;  // "members", "length" or a systematic's name
  int members = 0;
  std::int64_t particles = 0;
  double seconds = 0;  // lattice wall time of the point's members
  std::vector<Measurement> m;
};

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
  Point run(const Scene& scene, int members, const std::string& axis, lattice::EnsembleControl& control,
            double before = 0) {
    lattice::LatticeParams p = *lattice_params_of(scene, out_);  // checked when the scene was loaded
    p.members = members;
    const auto t0 = Clock::now();
    lattice::run_members(p, threads_, control);
    Point pt{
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

std::vector<double> column(const std::vector<Point>& pts, std::size_t k, bool error) {
  std::vector<double> v;
  for (const Point& p : pts) v.push_back(error ? p.m[k].error : p.m[k].value);
  return v;
}

std::vector<double> seconds_of(const std::vector<Point>& pts) {
  std::vector<double> v;
  for (const Point& p : pts) v.push_back(p.seconds);
  return v;
}

std::vector<int> members_of(const std::vector<Point>& pts) {
  std::vector<int> v;
  for (const Point& p : pts) v.push_back(p.members);
  return v;
}

ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json law_json(const ErrorLaw& law) {
  return {{"points", law.points},
          {"exponent", number(law.exponent.value)},
          {"exponent_err", number(law.exponent.error)},
          {"chi2", number(law.chi2)},
          {"degrees_of_freedom", law.degrees_of_freedom},
          {"coefficient", number(law.coefficient)}};
}

// The member counts of the three series: the user's where given, else the defaults or --quick's.
struct BenchCounts {
  int max_members, length_members, systematic_members;
};

BenchCounts bench_counts(const LatticeBenchOptions& o) {
  return {o.max_members.value_or(o.quick ? 16 : 64), o.length_members.value_or(o.quick ? 4 : 8),
          o.systematic_members.value_or(o.quick ? 4 : 16)};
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
  const std::optional<Scene> scene = run_scene(o.run, err);
  if (!scene || !lattice_params_of(*scene, err)) return kExitBadInput;
  std::vector<Systematic> systematics;
  for (const std::string& text : o.systematics) {
    const std::optional<Systematic> s = parse_systematic(text, err);
    if (!s) return kExitBadInput;
    systematics.push_back(*s);
  }
  if (systematics.empty()) systematics = default_systematics(*scene);
  std::vector<Scene> variants;
  for (const Systematic& s : systematics) {
    RunOptions vo = o.run;
    vo.scene.overrides = layered_overrides(vo.scene.overrides, s.overrides);
    std::optional<Scene> v = run_scene(vo, err);
    if (!v || !lattice_params_of(*v, err)) {
      fmt::print(err,
                 "silofill bench lattice: the systematic '{}' does not give a scene the lattice can run\n",
                 s.name);
      return kExitBadInput;
    }
    variants.push_back(*v);
  }
  const std::vector<double> lengths = o.quick ? std::vector<double>{1, 2} : std::vector<double>{0.5, 1, 2, 4};
  std::vector<std::string> names{"theta_rep_deg", "v0"};
  if (scene->is_mixture()) names.insert(names.begin(), "r");
  const int threads =
      o.run.threads.value_or(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  const fs::path dir = o.run.out_dir.value_or(fs::path("out") / "bench-lattice");
  const auto claim = claim_output_directory(dir, "bench lattice", ClaimMode::fresh, err);
  if (!claim) return kExitBadInput;

  fmt::print(out, "silofill bench lattice: scene '{}', {} threads\n", scene->name, threads);
  const StopSignal stop;
  Bench bench(o, names, threads, out);
  std::vector<Point> by_members, by_length, shifted;
  Point base;  // the first systematic_members members of the growing ensemble
  try {
    lattice::EnsembleControl growing;
    growing.stop = &stop.flag();
    for (int n = std::min(4, counts.max_members);; n = std::min(2 * n, counts.max_members)) {
      by_members.push_back(
          bench.run(*scene, n, "members", growing, by_members.empty() ? 0.0 : by_members.back().seconds));
      if (n == counts.max_members) break;
    }
    // The base of the shifts has as many members as each variant: the estimates themselves may depend on
    // the member count (the automatic fit ranges do), and that is not the variant's doing.
    const auto same = std::find_if(by_members.begin(), by_members.end(),
                                   [&](const Point& p) { return p.members == counts.systematic_members; });
    if (same != by_members.end()) {
      base = *same;
    } else {
      lattice::EnsembleControl first;
      first.finished.assign(growing.finished.begin(), growing.finished.begin() + counts.systematic_members);
      base = bench.run(*scene, counts.systematic_members, "base", first);
      base.seconds = kNaN;  // not timed: its members were run in the growing ensemble
    }
    for (double f : lengths) {
      Scene s = *scene;
      s.lattice.particles =
          std::max<std::int64_t>(1, std::llround(f * static_cast<double>(scene->lattice.particles)));
      lattice::EnsembleControl fresh;
      fresh.stop = &stop.flag();
      by_length.push_back(bench.run(s, counts.length_members, "length", fresh));
    }
    for (std::size_t k = 0; k < variants.size(); ++k) {
      lattice::EnsembleControl fresh;
      fresh.stop = &stop.flag();
      shifted.push_back(bench.run(variants[k], counts.systematic_members, systematics[k].name, fresh));
    }
  } catch (const lattice::Interrupted& stopped) {
    fmt::print(err, "silofill bench lattice: {}; nothing written\n", stopped.what());
    return kExitInterrupted;
  }

  for (const Systematic& sv : systematics)
    if (scene->is_mixture() && std::any_of(sv.overrides.begin(), sv.overrides.end(),
                                           [](const std::string& x) { return x.rfind("silo.L=", 0) == 0; }))
      bench.notes.push_back(fmt::format(
          "'{}' changes L, and r depends on L by the theory itself (closure A: r = gamma psi L / Q): its "
          "shift "
          "of r is physics, not an error of the estimate; those of theta_rep and v0 are finite-size effects",
          sv.name));

  // The laws, and where each systematic shift takes over from the ensemble-size law.
  std::vector<ErrorLaw> law_members, law_length;
  for (std::size_t k = 0; k < names.size(); ++k) {
    law_members.push_back(
        compare::fit_error_law(seconds_of(by_members), column(by_members, k, true), members_of(by_members)));
    law_length.push_back(
        compare::fit_error_law(seconds_of(by_length), column(by_length, k, true), members_of(by_length)));
  }
  std::vector<std::vector<compare::SystematicShift>> shifts(shifted.size());
  for (std::size_t s = 0; s < shifted.size(); ++s)
    for (std::size_t k = 0; k < names.size(); ++k)
      shifts[s].push_back(compare::systematic_shift(base.m[k], shifted[s].m[k], law_members[k]));

  // bench-lattice.csv: every point.
  const std::vector<std::string> header = scene_header_lines(*scene, o.run.command_line);
  std::vector<Point> all = by_members;
  all.insert(all.end(), by_length.begin(), by_length.end());
  all.insert(all.end(), shifted.begin(), shifted.end());
  compare::ProfileTable t;
  t.comments = header;
  t.comments.push_back(fmt::format(
      "error versus time: axis 'members' = one ensemble grown 4, 8, ... {} members (seconds cumulative), "
      "'length' = {} members at {} x lattice.particles, otherwise a systematic variant on {} members; "
      "seconds = lattice wall time on {} threads; *_err = the error silofill run reports ({} bootstrap "
      "resamples)",
      counts.max_members, counts.length_members, fmt::join(lengths, ", "), counts.systematic_members, threads,
      o.run.bootstrap));
  std::vector<std::string> axis;
  std::vector<double> members, particles;
  for (const Point& p : all) {
    axis.push_back(p.axis);
    members.push_back(p.members);
    particles.push_back(static_cast<double>(p.particles));
  }
  t.add_column("members", members);
  t.add_column("particles", particles);
  t.add_column("seconds", seconds_of(all));
  for (std::size_t k = 0; k < names.size(); ++k) {
    t.add_column(names[k], column(all, k, false));
    t.add_column(names[k] + "_err", column(all, k, true));
  }
  t.add_text_column("axis", axis);

  // systematics.csv: one row per (variant, quantity).
  compare::ProfileTable st;
  st.comments = header;
  st.comments.push_back(fmt::format(
      "systematic shifts: variant ({} members) - base ({} members); resolved when |shift| > 2 shift_err; "
      "size = |shift|, or |shift| + 2 shift_err when not resolved (an upper bound); takeover_seconds = the "
      "time at which the ensemble-size law c/sqrt(t) reaches size (a lower bound when not resolved)",
      counts.systematic_members, base.members));
  std::vector<std::string> s_name, s_set, s_quantity;
  std::vector<double> s_base, s_base_err, s_variant, s_variant_err, s_shift, s_shift_err, s_resolved, s_size,
      s_takeover;
  for (std::size_t s = 0; s < shifted.size(); ++s)
    for (std::size_t k = 0; k < names.size(); ++k) {
      const compare::SystematicShift& x = shifts[s][k];
      s_name.push_back(systematics[s].name);
      s_set.push_back(fmt::format("{}", fmt::join(systematics[s].overrides, " ")));
      s_quantity.push_back(names[k]);
      s_base.push_back(base.m[k].value), s_base_err.push_back(base.m[k].error);
      s_variant.push_back(shifted[s].m[k].value), s_variant_err.push_back(shifted[s].m[k].error);
      s_shift.push_back(x.shift.value), s_shift_err.push_back(x.shift.error);
      s_resolved.push_back(x.resolved ? 1 : 0), s_size.push_back(x.size),
          s_takeover.push_back(x.takeover_seconds);
    }
  st.add_column("base", s_base);
  st.add_column("base_err", s_base_err);
  st.add_column("variant", s_variant);
  st.add_column("variant_err", s_variant_err);
  st.add_column("shift", s_shift);
  st.add_column("shift_err", s_shift_err);
  st.add_column("resolved", s_resolved);
  st.add_column("size", s_size);
  st.add_column("takeover_seconds", s_takeover);
  st.add_text_column("systematic", s_name);
  st.add_text_column("quantity", s_quantity);
  st.add_text_column("set", s_set);

  // bench-lattice.png: one panel per quantity.
  compare::Figure fig;
  fig.title = fmt::format("silofill bench lattice: standard error against lattice wall time ({}, {} threads)",
                          scene->name, threads);
  fig.columns = static_cast<int>(names.size());
  fig.width = 700 * fig.columns;
  fig.height = 1300;
  for (std::size_t k = 0; k < names.size(); ++k) {
    compare::Panel panel{names[k], "lattice wall time (s)", names[k] + " standard error", {}};
    panel.log_x = panel.log_y = true;
    panel.key = "bottom left";
    compare::Series m{"ensemble size (4 ... " + std::to_string(counts.max_members) + " members)",
                      seconds_of(by_members), column(by_members, k, true), "linespoints pt 7 lw 2"};
    compare::Series l{"run length (" + std::to_string(counts.length_members) + " members)",
                      seconds_of(by_length), column(by_length, k, true), "linespoints pt 5 lw 2"};
    panel.series = {m, l};
    double t_hi = by_members.back().seconds;
    for (const auto& row : shifts)
      if (std::isfinite(row[k].takeover_seconds))
        t_hi = std::max(t_hi, std::min(row[k].takeover_seconds, 1e7));
    // The law is drawn from the earliest takeover (or the first point) to the latest.
    double t_lo = by_members.front().seconds;
    for (const auto& row : shifts)
      if (std::isfinite(row[k].takeover_seconds))
        t_lo = std::min(t_lo, std::max(row[k].takeover_seconds, 1e-3 * t_lo));
    const ErrorLaw& law = law_members[k];
    if (std::isfinite(law.coefficient))
      panel.series.push_back(
          {fmt::format("c/sqrt(t) (fitted slope {:.2f} +- {:.2f})", law.exponent.value, law.exponent.error),
           {t_lo, t_hi},
           {compare::law_error(law, t_lo), compare::law_error(law, t_hi)},
           "lines dt 2 lw 2 lc rgb 'black'"});
    for (std::size_t s = 0; s < shifts.size(); ++s) {
      const compare::SystematicShift& x = shifts[s][k];
      if (!std::isfinite(x.size) || !(x.size > 0)) continue;
      panel.series.push_back(
          {fmt::format("{}: {} {:.2g}", systematics[s].name, x.resolved ? "|shift|" : "|shift| <", x.size),
           {t_lo, t_hi},
           {x.size, x.size},
           x.resolved ? "lines lw 3" : "lines dt 3 lw 2"});
    }
    fig.panels.push_back(panel);
  }
  // The values themselves: the statistical error shrinks about a value that stays put (ensemble size) or
  // drifts (run length, or a systematic variant) — the drift is the systematic error.
  for (std::size_t k = 0; k < names.size(); ++k) {
    compare::Panel panel{names[k] + " (lines: +- one standard error)", "lattice wall time (s)", names[k], {}};
    panel.log_x = true;
    panel.key = "top right";
    auto add = [&](const std::vector<Point>& pts, const std::string& label, const std::string& style) {
      std::vector<double> lo, hi;
      for (const Point& p : pts)
        lo.push_back(p.m[k].value - p.m[k].error), hi.push_back(p.m[k].value + p.m[k].error);
      panel.series.push_back({label, seconds_of(pts), column(pts, k, false), "linespoints " + style});
      panel.series.push_back({"", seconds_of(pts), lo, "lines dt 3 " + style.substr(style.find("lc"))});
      panel.series.push_back({"", seconds_of(pts), hi, "lines dt 3 " + style.substr(style.find("lc"))});
    };
    add(by_members, "ensemble size", "pt 7 lw 2 lc rgb '#1f77b4'");
    add(by_length, "run length", "pt 5 lw 2 lc rgb '#d62728'");
    const char* colours[] = {"'#2ca02c'", "'#9467bd'", "'#8c564b'", "'#e377c2'", "'#7f7f7f'"};
    for (std::size_t s = 0; s < shifted.size(); ++s) {
      const std::string colour = std::string("lc rgb ") + colours[s % 5];
      const Measurement& v = shifted[s].m[k];
      panel.series.push_back(
          {systematics[s].name, {shifted[s].seconds}, {v.value}, "points pt 9 ps 2 " + colour});
      panel.series.push_back({"",
                              {shifted[s].seconds, shifted[s].seconds},
                              {v.value - v.error, v.value + v.error},
                              "lines lw 2 " + colour});
    }
    fig.panels.push_back(panel);
  }

  ordered_json j;
  j["silofill"] = {{"version", version()}, {"git", git_describe()}, {"command", o.run.command_line}};
  j["scene"] = {{"name", scene->name}, {"source", scene->source}, {"seed", scene->lattice.seed}};
  j["parameters"] = resolved_parameters_json(*scene);
  j["threads"] = threads;
  j["bootstrap"] = o.run.bootstrap;
  j["lattice_seconds_per_member"] = by_members.back().seconds / by_members.back().members;
  j["analysis_seconds"] = bench.analysis_seconds;
  for (std::size_t k = 0; k < names.size(); ++k) {
    ordered_json q;
    q["ensemble_size_law"] = law_json(law_members[k]);
    q["run_length_law"] = law_json(law_length[k]);
    q["base"] = {
        {"members", base.members}, {"value", number(base.m[k].value)}, {"err", number(base.m[k].error)}};
    ordered_json sys = ordered_json::array();
    for (std::size_t s = 0; s < shifts.size(); ++s) {
      const compare::SystematicShift& x = shifts[s][k];
      sys.push_back({{"name", systematics[s].name},
                     {"set", systematics[s].overrides},
                     {"shift", number(x.shift.value)},
                     {"shift_err", number(x.shift.error)},
                     {"resolved", x.resolved},
                     {"size", number(x.size)},
                     {"takeover_seconds", number(x.takeover_seconds)},
                     {"takeover_is_lower_bound", !x.resolved}});
    }
    q["systematics"] = sys;
    j["quantities"][names[k]] = q;
  }
  j["notes"] = bench.notes;

  try {
    fs::create_directories(dir);
    compare::write_csv(dir / "bench-lattice.csv", t);
    compare::write_csv(dir / "systematics.csv", st);
    compare::plot_png(dir / "bench-lattice.png", fig);
    compare::write_file_atomically(dir / "bench-lattice.json", j.dump(2) + "\n");
  } catch (const std::exception& ex) {
    fmt::print(err, "silofill bench lattice: {}\n", ex.what());
    return kExitFailure;
  }

  for (std::size_t k = 0; k < names.size(); ++k) {
    fmt::print(out, "  {}: error ~ t^{:.2f} +- {:.2f} (ensemble size), t^{:.2f} +- {:.2f} (run length)\n",
               names[k], law_members[k].exponent.value, law_members[k].exponent.error,
               law_length[k].exponent.value, law_length[k].exponent.error);
    for (std::size_t s = 0; s < shifts.size(); ++s) {
      const compare::SystematicShift& x = shifts[s][k];
      fmt::print(out, "    {}: shift {:+.3g} +- {:.2g} ({}); takes over after {}{:.3g} s\n",
                 systematics[s].name, x.shift.value, x.shift.error, x.resolved ? "resolved" : "not resolved",
                 x.resolved ? "" : ">= ", x.takeover_seconds);
    }
  }
  for (const std::string& n : bench.notes) fmt::print(out, "  note: {}\n", n);
  for (const char* f : {"bench-lattice.csv", "systematics.csv", "bench-lattice.png", "bench-lattice.json"})
    fmt::print(out, "  wrote {}\n", (dir / f).string());
  return kExitOk;
}

}  // namespace silofill::app
