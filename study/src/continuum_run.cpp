// `silofill continuum` (integrate a scene's surface-flow equations from an empty silo to the detected
// steady state) and `silofill bench continuum` (the work-precision study). Outputs: profiles.csv (the
// theory's column names), approach.csv (the time series), summary.json, profiles.png; bench: bench.csv and
// bench.png. Every CSV starts with the provenance and every resolved parameter.
#include "silofill/study/continuum_run.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "run_support.hpp"
#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/plot_profiles.hpp"
#include "silofill/compare/profile_table.hpp"
#include "silofill/continuum/mixture.hpp"
#include "silofill/continuum/monodisperse.hpp"
#include "silofill/continuum/pde/profiles.hpp"
#include "silofill/continuum/pde/run.hpp"
#include "silofill/continuum/pde/steady.hpp"
#include "silofill/scene/scene.hpp"
#include "silofill/study/build_info.hpp"
#include "silofill/study/continuum_checkpoint.hpp"
#include "silofill/study/lattice_checkpoint.hpp"
#include "silofill/study/output_directory.hpp"
#include "silofill/study/output_header.hpp"
#include "silofill/study/support.hpp"

namespace silofill::study {

using scene::Scene;

namespace {

namespace fs = std::filesystem;
namespace pde = continuum::pde;

// Least-squares slope of logit(R_up/R) against ln x for 10 <= x <= 0.9 L: the exponent r of Eqs. 4-5.
double fit_r(const pde::PdeProfiles& pr, double L) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    const double f = pr.R_up[k] / pr.R[k];
    if (pr.x[k] < 10.0 || pr.x[k] > 0.9 * L || !(f > 0 && f < 1)) continue;
    const double X = std::log(pr.x[k]), Y = std::log(f / (1 - f));
    n += 1, sx += X, sy += Y, sxx += X * X, sxy += X * Y;
  }
  return n > 2 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : std::nan("");
}

nlohmann::ordered_json stats_json(const pde::SolverStats& s) {
  return {{"method", s.method},
          {"steps", s.steps},
          {"rhs_evals", s.rhs_evals},
          {"rhs_evals_implicit", s.rhs_evals_implicit},
          {"jacobian_evals", s.jacobian_evals},
          {"linear_setups", s.linear_setups},
          {"error_test_fails", s.error_test_fails},
          {"nonlinear_iters", s.nonlinear_iters},
          {"nonlinear_conv_fails", s.nonlinear_conv_fails}};
}

// Largest relative error of R against the one-species thin-flow closed form (constant v or conservative
// v(theta)) at the faces with x >= x_min; NaN when the scene has no closed form the PDE must reach.
double closed_form_error(const Scene& scene, const pde::RunResult& r) {
  const continuum::TheoryParams& t = scene.theory;
  if (scene.is_mixture() || t.flow != continuum::FlowModel::thin ||
      scene.pde.advection != pde::Advection::conservative || scene.pde.exchange != pde::Exchange::dynamic)
    return std::nan("");
  const pde::PdeProfiles pr = pde::profiles(r.problem, r.y);
  double e = 0;
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    if (pr.x[k] < t.x_min) continue;
    const double exact = continuum::conservative_R(pr.x[k], t.Q, t.v0, t.L, t.lambda, t.gamma);
    e = std::max(e, std::abs(pr.R[k] / exact - 1));
  }
  return e;
}

// The error of the profiles as functions of x, where the lattice is compared: the PDE profiles (given at
// the points where the scheme's values live) interpolated linearly to x_j = 0.05 L + 1/3 + j < L (the outer
// region; 1/3 so that no x_j is ever a grid point of N = 50 * 2^k), against the closed form: max of
// |R/R_exact - 1| and |theta - theta_exact| / theta_rep. Unlike the error at the faces (exact for the
// upwind scheme up to the solver, physics.md §3 case 18) it falls with N, as dx^2 theta'', so the
// work-precision study shows what resolution costs. NaN without a closed form.
double profile_error(const Scene& scene, const pde::RunResult& r) {
  if (std::isnan(closed_form_error(scene, r))) return std::nan("");
  const continuum::TheoryParams& t = scene.theory;
  const pde::PdeProfiles pr = pde::profiles(r.problem, r.y);
  double e = 0;
  std::size_t k = 1;
  for (double x = 0.05 * t.L + 1.0 / 3.0; x < t.L; x += 1.0) {
    while (k + 1 < pr.x.size() && pr.x[k] < x) ++k;
    if (x < pr.x[k - 1] || x > pr.x[k]) continue;  // beyond the last point: the pouring wall's cell
    const double w = (x - pr.x[k - 1]) / (pr.x[k] - pr.x[k - 1]);
    const double R = (1 - w) * pr.R[k - 1] + w * pr.R[k];
    const double theta = (1 - w) * pr.theta[k - 1] + w * pr.theta[k];
    const double R_exact = continuum::conservative_R(x, t.Q, t.v0, t.L, t.lambda, t.gamma);
    const double theta_exact = continuum::conservative_theta(x, t.theta_rep, t.v0, t.lambda, t.gamma);
    e = std::max({e, std::abs(R / R_exact - 1), std::abs(theta - theta_exact) / t.theta_rep});
  }
  return e;
}

// The scene's method: the transient from an empty silo, or the grid-sequenced Newton solve (levels then
// records how each grid was solved).
pde::RunResult solve(const Scene& scene, pde::SteadyResult* newton = nullptr) {
  if (scene.pde.method == pde::Method::transient) return pde::run(scene.theory, scene.pde);
  pde::SteadyResult s = pde::solve_steady(scene.theory, scene.pde);
  pde::RunResult r = std::move(s.run);
  if (newton) *newton = std::move(s);
  return r;
}

nlohmann::ordered_json levels_json(const std::vector<pde::SteadyLevel>& levels) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const pde::SteadyLevel& l : levels)
    out.push_back({{"N", l.N},
                   {"how", l.how},
                   {"newton_iters", l.newton_iters},
                   {"steps", l.steps},
                   {"residual", l.residual},
                   {"seconds", l.seconds}});
  return out;
}

// The steady state: by Newton, or by the transient, in segments of checkpoint_every samples when asked
// (issue 8). kExitOk, or the exit code with a message on err.
int run_transient(const ContinuumOptions& options, const Scene& scene, const fs::path& dir,
                  const StopSignal& stop, pde::RunResult& r, std::ostream& err) {
  pde::RunOptions o;
  o.stop = &stop.flag();
  o.checkpoint_every = options.checkpoint_every;
  std::optional<pde::RunCheckpoint> from;
  if (options.resume) {
    try {
      from = read_continuum_checkpoint(dir);
    } catch (const std::exception& e) {
      fmt::print(err, "silofill continuum: cannot resume: {}\n", e.what());
      return kExitBadInput;
    }
    o.resume = &*from;
  }
  if (options.checkpoint_every > 0) {
    write_resume_file(dir, options.args);
    o.on_checkpoint = [&](const pde::RunCheckpoint& c) { write_continuum_checkpoint(dir, c); };
  }
  r = pde::run(scene.theory, scene.pde, o);
  if (!r.interrupted) return kExitOk;
  if (options.checkpoint_every > 0)
    fmt::print(err, "silofill continuum: interrupted at t = {:.6g}; continue with `silofill resume {}`\n",
               r.t, dir.string());
  else
    fmt::print(err, "silofill continuum: interrupted at t = {:.6g}; no checkpoint (use --checkpoint-every)\n",
               r.t);
  return kExitInterrupted;
}

int integrate(const ContinuumOptions& options, const Scene& scene, const fs::path& dir,
              const StopSignal& stop, pde::RunResult& r, pde::SteadyResult& newton, std::ostream& err) {
  try {
    if (scene.pde.method != pde::Method::newton) return run_transient(options, scene, dir, stop, r, err);
    if (options.checkpoint_every > 0 || options.resume)
      throw std::invalid_argument(
          "--checkpoint-every: the Newton method has no time to checkpoint (it takes "
          "milliseconds); use it without");
    r = solve(scene, &newton);
    return kExitOk;
  } catch (const std::invalid_argument& e) {
    fmt::print(err, "silofill continuum: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(err, "silofill continuum: the integration failed: {}\n", e.what());
    return kExitFailure;
  }
}

compare::ProfileTable profiles_table(const Scene& scene, const pde::RunResult& r, const pde::PdeProfiles& pr,
                                     const std::vector<std::string>& header) {
  compare::ProfileTable table;
  table.comments = header;
  table.comments.push_back(
      fmt::format("PDE state at t = {:.17g} ({}); rows at the cell {} where the scheme's R and slope live",
                  r.t, r.steady ? "steady" : "NOT steady", pr.located));
  table.comments.push_back(
      "columns: x, h (h(L) = 0, co-moving), theta (radians), R, v" +
      std::string(scene.is_mixture() ? ", R_up, R_dn, phi_up, phi_dn (Gamma_s/sum Gamma)" : ""));
  table.add_column("x", pr.x);
  table.add_column("h", pr.h);
  table.add_column("theta", pr.theta);
  table.add_column("R", pr.R);
  table.add_column("v", pr.v);
  if (scene.is_mixture()) {
    table.add_column("R_up", pr.R_up);
    table.add_column("R_dn", pr.R_dn);
    table.add_column("phi_up", pr.phi_up);
    table.add_column("phi_dn", pr.phi_dn);
  }
  return table;
}

// One sample quantity of every sample: 0 t, 1 mass_rel_err, 2 rise_residual, 3 roll_residual, 4 R_min,
// 5 front_x, 6 R_at_L, 7 steps.
std::vector<double> sample_column(const std::vector<pde::Sample>& samples, int k) {
  std::vector<double> c;
  for (const pde::Sample& s : samples) {
    const double v[8] = {s.t,     s.mass_rel_err, s.rise_residual, s.roll_residual,
                         s.R_min, s.front_x,      s.R_at_L,        static_cast<double>(s.steps)};
    c.push_back(v[k]);
  }
  return c;
}

compare::ProfileTable approach_table(const Scene& scene, const pde::RunResult& r,
                                     const std::vector<std::string>& header) {
  compare::ProfileTable approach;
  approach.comments = header;
  approach.comments.push_back(
      "approach to the steady state: rise_residual = max|dh/dt - Q/L|/(Q/L), roll_residual = "
      "max|dR/dt|/(Q/L), front_x = the toe" +
      std::string(scene.pde.method == pde::Method::newton
                      ? std::string("; method newton: the samples of the transient that started it where the "
                                    "pseudo-transient stalled (none when that started it: pseudo-time is not "
                                    "time)")
                      : ""));
  const char* names[8] = {"t",     "mass_rel_err", "rise_residual", "roll_residual",
                          "R_min", "front_x",      "R_at_L",        "steps"};
  for (int k = 0; k < 8; ++k) approach.add_column(names[k], sample_column(r.samples, k));
  return approach;
}

// The stratigraphy: every layer of every cell, bottom to top, heights absolute at the end of the run.
compare::ProfileTable stratigraphy_table(const pde::RunResult& r, const std::vector<std::string>& header) {
  compare::ProfileTable strata;
  strata.comments = header;
  strata.comments.push_back(fmt::format(
      "stratigraphy Phi(x, height) at t = {:.17g}: layers below the active layer (thickness {:g}; heights "
      "offset by it), bottom = top of the layer below",
      r.t, r.problem.active_layer));
  std::vector<double> sx, sb, st, sp;
  for (int i = 0; i < r.problem.N; ++i) {
    double bottom = 0;
    for (const pde::Layer& l : r.stratigraphy.cells()[static_cast<std::size_t>(i)]) {
      sx.push_back(r.problem.xc[static_cast<std::size_t>(i)]);
      sb.push_back(bottom);
      st.push_back(l.top);
      sp.push_back(l.phi_up);
      bottom = l.top;
    }
  }
  strata.add_column("x", sx);
  strata.add_column("z_bottom", sb);
  strata.add_column("z_top", st);
  strata.add_column("phi_up", sp);
  return strata;
}

// summary.json without its list of outputs.
nlohmann::ordered_json continuum_summary_json(const Scene& scene, const pde::RunResult& r,
                                              const pde::SteadyResult& newton, const pde::PdeProfiles& pr,
                                              const std::string& command_line) {
  nlohmann::ordered_json summary;
  summary["silofill"] = {{"version", version()}, {"git", git_describe()}, {"command", command_line}};
  summary["scene"] = {{"name", scene.name}, {"source", scene.source}};
  summary["parameters"] = resolved_parameters_json(scene);
  summary["steady"] = r.steady;
  summary["t_final"] = r.t;
  summary["t_steady"] = r.t_steady;
  summary["mass_balance_rel_err"] = r.mass_balance_rel_err;
  if (r.problem.matrix) summary["species_balance_rel_err"] = r.species_balance_rel_err;
  summary["R_min"] = r.R_min;
  summary["finite"] = r.finite;
  summary["solver"] = stats_json(r.stats);
  if (scene.pde.method == pde::Method::newton) {
    summary["newton_levels"] = levels_json(newton.levels);
    summary["conservation_rel_err"] = newton.conservation_rel_err;
  }
  const double e = closed_form_error(scene, r);
  if (std::isfinite(e)) summary["closed_form_R_max_rel_err"] = e;
  if (scene.is_mixture() && (scene.pde.closure == pde::Closure::A ||
                             (scene.pde.closure == pde::Closure::matrix && scene.pde.matrix.thick))) {
    const auto& m = *scene.theory.mixture;
    summary["r_fit"] = fit_r(pr, scene.theory.L);
    summary["r_theory"] = continuum::closure_a_exponent(scene.theory.gamma, m.theta_up - m.theta_dn,
                                                        scene.theory.L, scene.theory.Q);
  }
  return summary;
}

compare::Figure continuum_figure(const Scene& scene, const pde::RunResult& r, const pde::PdeProfiles& pr) {
  compare::Figure fig;
  fig.title = fmt::format("silofill continuum: {}", scene.name);
  std::vector<double> theta_deg;
  for (double th : pr.theta) theta_deg.push_back(degrees(th));
  fig.panels.push_back({"rolling layer", "x", "R", {{"R (PDE)", pr.x, pr.R}}});
  fig.panels.push_back({"angle", "x", "theta (deg)", {{"theta (PDE)", pr.x, theta_deg}}});
  fig.panels.push_back({"height", "x", "h", {{"h (PDE)", pr.x, pr.h}}});
  fig.panels.push_back(
      {"approach",
       "t",
       "rise residual",
       {{"max|dh/dt - Q/L|/(Q/L)", sample_column(r.samples, 0), sample_column(r.samples, 2)}}});
  return fig;
}

void print_continuum(std::ostream& out, const Scene& scene, const pde::RunResult& r,
                     const pde::SteadyResult& newton, const nlohmann::ordered_json& summary,
                     const std::vector<std::string>& files) {
  const std::vector<pde::SteadyLevel>& levels = newton.levels;
  if (scene.pde.method == pde::Method::newton) {
    // The grid that gave Newton its start: the first that did not hand it on.
    const auto start = std::find_if(levels.begin(), levels.end(), [](const pde::SteadyLevel& l) {
      return l.how.find("start handed to the next grid") == std::string::npos;
    });
    fmt::print(
        out,
        "silofill continuum: scene '{}': {} by Newton over {} grids ({:.3f} s; start on N = {}: {}, {} "
        "steps)\n",
        scene.name, r.steady ? "steady" : "NOT steady", levels.size(), r.wall_seconds, start->N, start->how,
        start->steps);
  } else
    fmt::print(out, "silofill continuum: scene '{}': {} at t = {:.6g} after {} steps ({:.3f} s)\n",
               scene.name, r.steady ? "steady" : "NOT steady", r.t, r.stats.steps, r.wall_seconds);
  if (scene.pde.method == pde::Method::newton)
    fmt::print(out, "  mass balance in rate form |sum dx f| / Q = {:.3g} at the steady state\n",
               newton.conservation_rel_err);
  else
    fmt::print(out, "  mass balance error {:.3g} (largest relative over the run)\n", r.mass_balance_rel_err);
  if (summary.contains("r_fit"))
    fmt::print(out, "  r_fit = {:.6g}, r_theory = {:.6g}\n", summary["r_fit"].get<double>(),
               summary["r_theory"].get<double>());
  for (const std::string& f : files) fmt::print(out, "  wrote {}\n", f);
}

}  // namespace

int continuum_command(const ContinuumOptions& options, std::ostream& out, std::ostream& err) {
  const std::optional<Scene> scene = load_selected_scene(options.scene, err);
  if (!scene) return kExitBadInput;
  const fs::path dir = options.out_dir.value_or(fs::path("out") / scene->name);
  const auto claim =
      claim_output_directory(dir, "continuum", options.resume ? ClaimMode::resume : ClaimMode::fresh, err);
  if (!claim) return kExitBadInput;
  pde::RunResult r;
  pde::SteadyResult newton;
  const StopSignal stop;
  if (const int code = integrate(options, *scene, dir, stop, r, newton, err); code != kExitOk) return code;
  const pde::PdeProfiles pr = pde::profiles(r.problem, r.y);
  const std::string command_line = result_relevant_command_line(options.command_line);
  const std::vector<std::string> header = scene_header_lines(*scene, command_line);
  compare::write_csv(dir / "profiles.csv", profiles_table(*scene, r, pr, header));
  compare::write_csv(dir / "approach.csv", approach_table(*scene, r, header));
  std::vector<std::string> files = {(dir / "profiles.csv").string(), (dir / "approach.csv").string()};
  if (r.problem.matrix) {
    compare::write_csv(dir / "stratigraphy.csv", stratigraphy_table(r, header));
    files.push_back((dir / "stratigraphy.csv").string());
  }
  nlohmann::ordered_json summary = continuum_summary_json(*scene, r, newton, pr, command_line);
  if (options.plot) {
    compare::plot_png(dir / "profiles.png", continuum_figure(*scene, r, pr));
    files.push_back((dir / "profiles.png").string());
  }
  files.push_back((dir / "summary.json").string());
  summary["outputs"] = files;
  compare::write_file_atomically(dir / "summary.json", summary.dump(2) + "\n");
  // The wall time, the one thing that differs between identical runs, is kept out of summary.json.
  compare::write_file_atomically(
      dir / "timing.json",
      nlohmann::ordered_json{{"wall_seconds", r.wall_seconds}, {"resumed", options.resume}}.dump(2) + "\n");
  files.push_back((dir / "timing.json").string());
  print_continuum(out, *scene, r, newton, summary, files);
  remove_checkpoint(dir);  // complete: nothing left to resume
  return r.steady ? kExitOk : kExitFailure;
}

namespace {

// One series of the work-precision study: how the steady state is computed.
struct BenchMethod {
  pde::Method method;
  pde::Integrator integrator;  // for newton: that of the coarse transient
  std::string name;
};

// Pareto front over (wall, error): a point is on it when no other point is at least as fast and at least
// as accurate, and strictly better in one. Only points with a finite error count.
std::vector<double> pareto_flags(const std::vector<double>& wall, const std::vector<double>& err,
                                 const std::vector<std::size_t>& members) {
  std::vector<double> flag(wall.size(), 0.0);
  for (std::size_t a : members) {
    if (!std::isfinite(err[a]) || !std::isfinite(wall[a])) continue;
    bool dominated = false;
    for (std::size_t b : members)
      if (b != a && std::isfinite(err[b]) && std::isfinite(wall[b]) && wall[b] <= wall[a] &&
          err[b] <= err[a] && (wall[b] < wall[a] || err[b] < err[a]))
        dominated = true;
    flag[a] = dominated ? 0.0 : 1.0;
  }
  return flag;
}

// The points of the work-precision study, one row each (bench.csv's columns).
struct BenchRows {
  std::vector<double> N, tol, wall, rhs, jac, steps, err, face_err, steady, is_default;
  std::vector<std::string> name, method;
};

// Runs one point (median of options.repeats runs) and appends its row; false when it failed or was slower
// than the budget.
bool bench_point(const ContinuumBenchOptions& options, const Scene& scene, const BenchMethod& m, int N,
                 double tol, BenchRows& rows, std::ostream& out) {
  Scene s = scene;
  s.pde.method = m.method;
  s.pde.N = N;
  s.pde.rtol = tol;
  s.pde.integrator = m.integrator;
  s.pde.steady_tol = std::max(10 * tol, 1e-9);
  std::vector<double> walls;
  pde::RunResult r;
  try {
    for (int k = 0; k < std::max(1, options.repeats); ++k) {
      r = solve(s);
      walls.push_back(r.wall_seconds);
      if (r.wall_seconds > options.budget_seconds) break;  // one run says enough
    }
  } catch (const std::exception& e) {
    fmt::print(out, "  {} N={} tol={:g}: failed: {}\n", m.name, N, tol, e.what());
    return false;
  }
  std::sort(walls.begin(), walls.end());
  const bool is_default = m.method == scene.pde.method && m.integrator == scene.pde.integrator &&
                          N == scene.pde.N && tol == scene.pde.rtol;
  rows.name.push_back(m.name);
  rows.method.push_back(std::string(pde::to_string(m.method)));
  rows.N.push_back(N), rows.tol.push_back(tol);
  rows.wall.push_back(walls[walls.size() / 2]);
  rows.rhs.push_back(static_cast<double>(r.stats.rhs_evals + r.stats.rhs_evals_implicit));
  rows.jac.push_back(static_cast<double>(r.stats.jacobian_evals));
  rows.steps.push_back(static_cast<double>(r.stats.steps));
  rows.err.push_back(profile_error(s, r));
  rows.face_err.push_back(closed_form_error(s, r));
  rows.steady.push_back(r.steady ? 1 : 0);
  rows.is_default.push_back(is_default ? 1 : 0);
  fmt::print(out, "  {} N={} tol={:g}: {:.4f} s, error {:.3g}{}\n", m.name, N, tol, rows.wall.back(),
             rows.err.back(), r.steady ? "" : " (not steady)");
  out.flush();  // a long study shows its progress
  return rows.wall.back() <= options.budget_seconds;
}

// Every integrator at every tolerance over the grids, each series up to the first point over the budget,
// and the scene's own setting.
BenchRows bench_points(const ContinuumBenchOptions& options, const Scene& scene, std::ostream& out) {
  const std::vector<double> tols =
      options.quick ? std::vector<double>{1e-4, 1e-6} : std::vector<double>{1e-3, 1e-4, 1e-6, 1e-8, 1e-10};
  const std::vector<int> grids =
      options.quick ? std::vector<int>{50, 100} : std::vector<int>{50, 100, 200, 400, 800, 1600, 3200};
  const std::vector<BenchMethod> methods = {
      {pde::Method::transient, pde::Integrator::cvode_bdf, "cvode-bdf"},
      {pde::Method::transient, pde::Integrator::arkode_imex, "arkode-imex"},
      {pde::Method::transient, pde::Integrator::arkode_erk, "arkode-erk"},
      {pde::Method::newton, pde::Integrator::cvode_bdf, "newton"}};
  BenchRows rows;
  for (const BenchMethod& m : methods)
    for (double tol : tols)
      for (int N : grids)
        if (!bench_point(options, scene, m, N, tol, rows, out)) break;  // finer grids would only be slower
  // The scene's own setting is always measured, so that the plot can mark it.
  if (std::find(rows.is_default.begin(), rows.is_default.end(), 1.0) == rows.is_default.end()) {
    const std::string name = scene.pde.method == pde::Method::newton
                                 ? std::string("newton")
                                 : std::string(pde::to_string(scene.pde.integrator));
    bench_point(options, scene, {scene.pde.method, scene.pde.integrator, name}, scene.pde.N, scene.pde.rtol,
                rows, out);
  }
  return rows;
}

compare::ProfileTable bench_table(const ContinuumBenchOptions& options, const Scene& scene,
                                  const BenchRows& rows, const std::vector<double>& front_transient,
                                  const std::vector<double>& front_all) {
  compare::ProfileTable t;
  t.comments = scene_header_lines(scene, options.command_line);
  t.comments.push_back(fmt::format(
      "work-precision: wall = median of {} runs (one when a run exceeded {:g} s) from an empty silo to the "
      "steady state (steady_tol = max(10 tol, 1e-9)); tol is rtol for the transient, and for newton that of "
      "the coarse transient it falls back on where the pseudo-transient start stalls; error = the profile "
      "error (profiles interpolated linearly to x = 0.05 L + 1/3 "
      "+ j, vs the closed form: max of |R/R_exact - 1| and |theta - theta_exact|/theta_rep); "
      "face_error = max |R/R_exact - 1| at the faces (exact for upwind up to the solver); a series "
      "stops at the first N slower than the budget; pareto_transient / pareto_all: on the front of the "
      "transient points / of all points",
      options.repeats, options.budget_seconds));
  t.add_column("N", rows.N);
  t.add_column("tol", rows.tol);
  t.add_column("wall_seconds", rows.wall);
  t.add_column("rhs_evals", rows.rhs);
  t.add_column("jacobian_evals", rows.jac);
  t.add_column("steps", rows.steps);
  t.add_column("error", rows.err);
  t.add_column("face_error", rows.face_err);
  t.add_column("steady", rows.steady);
  t.add_column("scene_default", rows.is_default);
  t.add_column("pareto_transient", front_transient);
  t.add_column("pareto_all", front_all);
  t.add_text_column("integrator", rows.name);
  t.add_text_column("method", rows.method);
  return t;
}

compare::Figure bench_figure(const Scene& scene, const BenchRows& rows,
                             const std::vector<double>& front_all) {
  compare::Figure fig;
  fig.title = fmt::format("silofill bench continuum: work-precision ({})", scene.name);
  fig.columns = 1;
  fig.width = 1400;
  compare::Panel panel{"error vs wall time (lines: one integrator and tolerance over N)",
                       "wall time (s)",
                       "profile error vs the closed form (R, theta for x >= 0.05 L)",
                       {}};
  panel.log_x = panel.log_y = true;
  panel.key = "outside right";
  for (std::size_t k = 0; k < rows.N.size(); ++k) {
    const std::string label = fmt::format("{} tol={:g}", rows.name[k], rows.tol[k]);
    auto it = std::find_if(panel.series.begin(), panel.series.end(),
                           [&](const compare::Series& s) { return s.label == label; });
    if (it == panel.series.end())
      it = panel.series.insert(panel.series.end(), {label, {}, {}, "linespoints"});
    it->x.push_back(rows.wall[k]);
    it->y.push_back(rows.err[k]);
  }
  compare::Series front{"Pareto front (all)", {}, {}, "points pt 6 ps 2.5 lc rgb 'black'"};
  for (std::size_t k = 0; k < rows.N.size(); ++k)
    if (front_all[k] == 1) front.x.push_back(rows.wall[k]), front.y.push_back(rows.err[k]);
  panel.series.push_back(front);
  for (std::size_t k = 0; k < rows.N.size(); ++k)
    if (rows.is_default[k] == 1)
      panel.series.push_back(
          {"scene default", {rows.wall[k]}, {rows.err[k]}, "points pt 7 ps 3 lc rgb 'red'"});
  fig.panels.push_back(panel);
  return fig;
}

}  // namespace

int continuum_bench_command(const ContinuumBenchOptions& options, std::ostream& out, std::ostream& err) {
  std::optional<Scene> scene = load_selected_scene(options.scene, err);
  if (!scene) return kExitBadInput;
  const fs::path dir = options.out_dir.value_or(fs::path("out") / "bench-continuum");
  const auto claim = claim_output_directory(dir, "bench continuum", ClaimMode::fresh, err);
  if (!claim) return kExitBadInput;
  const BenchRows rows = bench_points(options, *scene, out);
  // Fronts: among the transient integrations (the only way to get the approach to the steady state) and
  // among every point.
  std::vector<std::size_t> all(rows.N.size()), transient;
  for (std::size_t k = 0; k < rows.N.size(); ++k) {
    all[k] = k;
    if (rows.method[k] == "transient") transient.push_back(k);
  }
  const std::vector<double> front_transient = pareto_flags(rows.wall, rows.err, transient);
  const std::vector<double> front_all = pareto_flags(rows.wall, rows.err, all);
  compare::write_csv(dir / "bench.csv", bench_table(options, *scene, rows, front_transient, front_all));
  compare::plot_png(dir / "bench.png", bench_figure(*scene, rows, front_all));
  bool default_on_front = false;
  for (std::size_t k = 0; k < rows.N.size(); ++k)
    if (rows.is_default[k] == 1) default_on_front = front_transient[k] == 1 || front_all[k] == 1;
  fmt::print(out, "  the scene default (N = {}, tol = {:g}) is {}on a Pareto front\n", scene->pde.N,
             scene->pde.rtol, default_on_front ? "" : "NOT ");
  fmt::print(out, "  wrote {}\n  wrote {}\n", (dir / "bench.csv").string(), (dir / "bench.png").string());
  return kExitOk;
}

}  // namespace silofill::study
