// `silofill lattice`: fill silos with the GMLG and write what they measure.
#include "silofill/study/lattice_run.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <numbers>
#include <thread>
#include <utility>

#include "checkpointed_ensemble.hpp"
#include "pile_exchange_law.hpp"
#include "run_events.hpp"
#include "run_support.hpp"
#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/plot_profiles.hpp"
#include "silofill/compare/profile_table.hpp"
#include "silofill/compare/snapshot_image.hpp"
#include "silofill/compare/species_snapshot.hpp"
#include "silofill/lattice/ensemble.hpp"
#include "silofill/lattice/geometry.hpp"
#include "silofill/scene/lattice_checks.hpp"
#include "silofill/study/build_info.hpp"
#include "silofill/study/lattice_checkpoint.hpp"
#include "silofill/study/output_directory.hpp"
#include "silofill/study/output_header.hpp"
#include "silofill/study/support.hpp"

namespace silofill::study {

using scene::lattice_params_of;
using scene::Scene;

namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

// The steady window's rule, as summary.json states it.
std::string steady_rule(const lattice::LatticeParams& p) {
  const char* reach = p.steady_from == lattice::SteadyFrom::touch
                          ? "pile first touched the far wall at t_reach"
                          : "far wall's column first at least half as high as the pouring wall's at t_reach";
  return fmt::format("{}; window from {} t_reach to the end", reach, p.steady_after);
}

// Quiet steps (no non-static particle in the silo) over all members' windows, and the distribution of the
// quiet runs' lengths: the statistic of intermittent (avalanche) growth below Q ~ 0.1 (physics.md 1.1).
ordered_json intermittency_json(std::int64_t quiet, std::int64_t steps,
                                const std::vector<std::int64_t>& runs) {
  ordered_json bins = ordered_json::array();
  std::int64_t count = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    count += runs[k];
    if (runs[k] > 0)
      bins.push_back(
          {{"from", std::int64_t{1} << k}, {"below", std::int64_t{1} << (k + 1)}, {"runs", runs[k]}});
  }
  return {
      {"quiet_fraction", steps > 0 ? static_cast<double>(quiet) / static_cast<double>(steps) : 0.0},
      {"quiet_runs", count},
      {"mean_quiet_run", count > 0 ? static_cast<double>(quiet) / static_cast<double>(count) : 0.0},
      {"quiet_run_lengths", bins},
      {"meaning",
       "steps of the members' windows in which the silo holds no non-static particle, and the runs of such "
       "quiet steps by length (log2 bins, in steps): long quiet runs are intermittent (avalanche) growth"}};
}

compare::ProfileTable profiles_table(const Scene& scene, const lattice::EnsembleProfiles& e,
                                     const std::string& command_line) {
  compare::ProfileTable t;
  t.comments = scene_header_lines(scene, command_line);
  t.comments.push_back(
      fmt::format("observables (physics.md 1.5): column b at x = b + 1/2; h = column top (highest bulk row x "
                  "sqrt(3)/2) minus "
                  "the mean over columns, sampled every {} rows of growth; theta = atan of the least-squares "
                  "dh/dx over {} "
                  "columns; R = non-bulk particles per column and J = their leftward velocity sum, averaged "
                  "over every step "
                  "of the steady window; v = J/R per member; *_err = standard error over {} members",
                  scene.lattice.sample_rows, scene.lattice.slope_window, e.members.size()));
  t.comments.push_back(fmt::format("theta_rep = {:.17g} +- {:.17g} rad: slope of h over columns [{}, {})",
                                   e.theta_rep, e.theta_rep_err, e.outer_first, e.outer_last));
  t.add_column("x", e.x);
  t.add_column("h", e.h);
  t.add_column("h_err", e.h_err);
  t.add_column("theta", e.theta);
  t.add_column("theta_err", e.theta_err);
  t.add_column("R", e.R);
  t.add_column("R_err", e.R_err);
  t.add_column("J", e.J);
  t.add_column("J_err", e.J_err);
  t.add_column("v", e.v);
  t.add_column("v_err", e.v_err);
  if (scene.lattice.flight_rows > 0) {
    t.comments.push_back(fmt::format(
        "free flight: F = non-bulk particles more than {} rows above their column's top (highest bulk row), "
        "per column and step of the window; they are left out of R, J and v (and the species columns), "
        "which are the rolling layer alone; JF = their leftward velocity sum, measured as J is, so that "
        "J + JF is the leftward flux of all non-bulk particles",
        scene.lattice.flight_rows));
    t.add_column("F", e.F);
    t.add_column("F_err", e.F_err);
    t.add_column("JF", e.JF);
    t.add_column("JF_err", e.JF_err);
  }
  t.comments.push_back(
      "moving grains: R_moving = the movers among the particles R counts (its non-bulk rest particles left "
      "out), per column and step of the window, so that J/R_moving is the mean leftward velocity of the "
      "grains that move");
  t.add_column("R_moving", e.R_moving);
  t.add_column("R_moving_err", e.R_moving_err);
  if (e.two_species) {
    const lattice::SpeciesProfiles& s = e.species;
    t.comments.push_back(
        "two species: R_a, J_a, v_a = J_a/R_a as R, J, v for the particles of species a (up: the stickier); "
        "phi_a = the fraction of species a among the grains that became bulk in the column during the "
        "window (nan where none did)");
    for (auto [name, values] : std::initializer_list<std::pair<const char*, const std::vector<double>*>>{
             {"R_up", &s.R_up},
             {"R_up_err", &s.R_up_err},
             {"R_dn", &s.R_dn},
             {"R_dn_err", &s.R_dn_err},
             {"J_up", &s.J_up},
             {"J_up_err", &s.J_up_err},
             {"J_dn", &s.J_dn},
             {"J_dn_err", &s.J_dn_err},
             {"v_up", &s.v_up},
             {"v_up_err", &s.v_up_err},
             {"v_dn", &s.v_dn},
             {"v_dn_err", &s.v_dn_err},
             {"phi_up", &s.phi_up},
             {"phi_up_err", &s.phi_up_err},
             {"phi_dn", &s.phi_dn},
             {"phi_dn_err", &s.phi_dn_err}})
      t.add_column(name, *values);
  }
  return t;
}

compare::Figure profiles_figure(const lattice::EnsembleProfiles& e, const std::string& title) {
  std::vector<double> theta_deg;
  for (double t : e.theta) theta_deg.push_back(degrees(t));
  compare::Figure f;
  f.title = title;
  f.panels.push_back({"height (co-moving, mean subtracted)",
                      "x (lattice constants)",
                      "h (lattice constants)",
                      {{"h(x)", e.x, e.h}}});
  f.panels.push_back(
      {"surface angle", "x (lattice constants)", "theta (degrees)", {{"theta(x)", e.x, theta_deg}}});
  f.panels.push_back(
      {"rolling particles", "x (lattice constants)", "R (particles per column)", {{"R(x)", e.x, e.R}}});
  f.panels.push_back(
      {"rolling velocity (leftward)", "x (lattice constants)", "v = J/R", {{"v(x)", e.x, e.v}}});
  if (e.two_species) {
    const lattice::SpeciesProfiles& s = e.species;
    f.panels[2].series.push_back({"R_up(x)", e.x, s.R_up});
    f.panels[2].series.push_back({"R_dn(x)", e.x, s.R_dn});
    f.panels[3].series.push_back({"v_up(x)", e.x, s.v_up});
    f.panels[3].series.push_back({"v_dn(x)", e.x, s.v_dn});
    f.panels.push_back({"composition of what becomes bulk",
                        "x (lattice constants)",
                        "Phi",
                        {{"Phi_up(x)", e.x, s.phi_up}, {"Phi_dn(x)", e.x, s.phi_dn}}});
    f.height = 1300;
  }
  return f;
}

// What the members give together: their events, the particles present, the steady windows and the
// intermittency of the rolling layer.
struct EnsembleTotals {
  lattice::Counters events;
  std::int64_t present = 0, present_up = 0, steady_members = 0, samples = 0;
  double rolling_mean = 0.0, rolling_cv = 0.0;  // member averages
  std::int64_t quiet_steps = 0, window_steps = 0;
  std::vector<std::int64_t> quiet_runs;
  std::uint32_t window_start = 0, window_end = 0;  // the latest over the members
};

EnsembleTotals ensemble_totals(const lattice::EnsembleProfiles& e) {
  EnsembleTotals t;
  for (const lattice::MemberProfiles& m : e.members) {
    t.events += m.counters;
    t.present += m.present;
    t.present_up += m.present_up;
    t.steady_members += m.steady;
    t.samples += m.samples;
    t.rolling_mean += m.rolling_mean / static_cast<double>(e.members.size());
    t.rolling_cv += m.rolling_cv / static_cast<double>(e.members.size());
    t.quiet_steps += m.quiet_steps;
    t.window_steps += m.window_steps;
    t.quiet_runs.resize(std::max(t.quiet_runs.size(), m.quiet_runs.size()), 0);
    for (std::size_t k = 0; k < m.quiet_runs.size(); ++k) t.quiet_runs[k] += m.quiet_runs[k];
    t.window_start = std::max(t.window_start, m.steady_step);
    t.window_end = std::max(t.window_end, m.end_step);
  }
  return t;
}

// Each species is conserved like the total: injected = present + lost, checked in every member.
void add_species(ordered_json& summary, const lattice::EnsembleProfiles& e,
                 const lattice::LatticeParams& params, const EnsembleTotals& t) {
  const lattice::Counters& c = t.events;
  summary["particles_injected_up"] = c.injected_up;
  summary["particles_injected_dn"] = c.injected - c.injected_up;
  summary["particles_present_up"] = t.present_up;
  summary["particles_present_dn"] = t.present - t.present_up;
  summary["particles_lost_up"] = c.lost_up;
  summary["particles_lost_dn"] = c.lost - c.lost_up;
  summary["injection_blocked_up"] = c.injection_blocked_up;
  summary["injection_blocked_dn"] = c.injection_blocked - c.injection_blocked_up;
  const lattice::FrictionMatrix mu = lattice::friction_matrix(params);
  summary["friction_matrix"] = {{"up_on_up", mu[lattice::kUp][lattice::kUp]},
                                {"up_on_dn", mu[lattice::kUp][lattice::kDn]},
                                {"dn_on_up", mu[lattice::kDn][lattice::kUp]},
                                {"dn_on_dn", mu[lattice::kDn][lattice::kDn]},
                                {"meaning", "mover species on obstacle species (physics.md 1.1)"}};
  const lattice::SpeciesProfiles& sp = e.species;
  summary["segregation"] = {
      {"phi_dn_far", sp.phi_dn_far.mean},
      {"phi_dn_far_err", sp.phi_dn_far.err},
      {"phi_dn_near", sp.phi_dn_near.mean},
      {"phi_dn_near_err", sp.phi_dn_near.err},
      {"phi_dn_rise", sp.phi_dn_rise.mean},
      {"phi_dn_rise_err", sp.phi_dn_rise.err},
      {"far_columns", {0, sp.far_last}},
      {"near_columns", {sp.near_first, params.columns}},
      {"meaning",
       "fraction of dn among the grains that became bulk during the window, pooled over the columns next "
       "to the far wall (far) and next to the pouring wall (near), per member; rise = far - near per "
       "member; mean and standard error over the members"}};
}

// The pile's angle, its exchange law, the steady window and the rolling layer.
void add_pile(ordered_json& summary, const Scene& scene, const lattice::EnsembleProfiles& e,
              const PileExchangeLaw& law, const EnsembleTotals& t) {
  summary["theta_rep_deg"] = degrees(e.theta_rep);
  summary["theta_rep_deg_err"] = degrees(e.theta_rep_err);
  summary["outer_region_columns"] = {e.outer_first, e.outer_last};
  summary["exchange_law"] = exchange_law_json(law);
  summary["steady_window"] = {{"members_steady", t.steady_members},
                              {"latest_start_step", t.window_start},
                              {"latest_end_step", t.window_end},
                              {"height_samples", t.samples},
                              {"rule", steady_rule(scene.lattice)}};
  summary["rolling_particles"] = {{"mean", t.rolling_mean},
                                  {"cv", t.rolling_cv},
                                  {"meaning",
                                   "all non-bulk particles per step of the window, member average; a "
                                   "large coefficient of variation is intermittent (avalanche) growth"}};
  summary["rolling_layer"] =
      scene.lattice.flight_rows > 0
          ? fmt::format(
                "R counts the non-bulk particles at most {} rows above their column's top; those "
                "higher are in free flight (F in profiles.csv)",
                scene.lattice.flight_rows)
          : std::string(
                "R counts every non-bulk particle of the column (no free-flight class: lattice.flight_rows = "
                "0)");
  summary["intermittency"] = intermittency_json(t.quiet_steps, t.window_steps, t.quiet_runs);
}

ordered_json lattice_summary_json(const Scene& scene, const lattice::LatticeParams& params,
                                  const lattice::EnsembleProfiles& e, const EnsembleTotals& t,
                                  const PileExchangeLaw& law, const std::string& command_line) {
  ordered_json summary;
  summary["silofill"] = {{"version", version()}, {"git", git_describe()}, {"command", command_line}};
  summary["seed"] = scene.lattice.seed;
  summary["members"] = scene.lattice.members;
  summary["particles_injected"] = t.events.injected;
  summary["particles_present"] = t.present;
  summary["particles_lost"] = t.events.lost;
  summary["injection_blocked"] = t.events.injection_blocked;
  if (e.two_species) add_species(summary, e, params, t);
  add_pile(summary, scene, e, law, t);
  summary["events"] = event_counts_json(e);
  summary["scene"] = {
      {"name", scene.name}, {"source", scene.source}, {"parameters", resolved_parameters_json(scene)}};
  return summary;
}

std::vector<fs::path> write_lattice_figures(const fs::path& dir, const Scene& scene,
                                            const lattice::LatticeParams& params,
                                            const lattice::EnsembleProfiles& e) {
  const std::string title = fmt::format("{}: member 0 after {} particles", scene.name, params.particles);
  if (e.two_species)
    compare::plot_png(dir / "snapshot.png", compare::species_snapshot_figure(
                                                e.members.front().species_snapshot, params.columns, title));
  else
    compare::plot_snapshot(dir / "snapshot.png", e.members.front().snapshot, params.columns, title);
  compare::plot_png(dir / "profiles.png",
                    profiles_figure(e, fmt::format("silofill lattice: {}", scene.name)));
  return {dir / "snapshot.png", dir / "profiles.png"};
}

void print_lattice(std::ostream& out, const Scene& scene, const lattice::LatticeParams& params,
                   const lattice::EnsembleProfiles& e, const EnsembleTotals& t, const PileExchangeLaw& law,
                   double wall_seconds, const std::vector<fs::path>& written) {
  fmt::print(out, "silofill lattice: scene '{}' ({}), {} members x {} particles, seed {}\n", scene.name,
             scene.source, scene.lattice.members, params.particles, scene.lattice.seed);
  fmt::print(out, "  theta_rep = {:.2f} +- {:.2f} deg (outer region), {} of {} members steady, {} lost\n",
             degrees(e.theta_rep), degrees(e.theta_rep_err), t.steady_members, e.members.size(),
             t.events.lost);
  if (law.fit)
    fmt::print(
        out,
        "  exchange law theta = theta_rep - K/R over [{:.4g}, {:.4g}]: theta_rep = {:.2f} +- {:.2f} deg, "
        "gamma = {:.3g} +- {:.2g}, {}\n",
        law.fit->x_lo, law.fit->x_hi, degrees(law.fit->theta_rep.value), degrees(law.fit->theta_rep.error),
        law.fit->gamma.value, law.fit->gamma.error,
        law.errors_from_scatter ? std::string("errors from the scatter about the law")
                                : fmt::format("chi2/dof {:.2f}", law.fit->chi2_per_dof()));
  else
    fmt::print(out, "  no exchange-law angle: {}\n", law.why_not);
  if (e.two_species)
    fmt::print(
        out, "  Phi_dn = {:.3f} +- {:.3f} next to the far wall, {:.3f} +- {:.3f} next to the pouring wall\n",
        e.species.phi_dn_far.mean, e.species.phi_dn_far.err, e.species.phi_dn_near.mean,
        e.species.phi_dn_near.err);
  fmt::print(out, "  {:.2f} s wall\n", wall_seconds);
  for (const fs::path& f : written) fmt::print(out, "  wrote {}\n", f.string());
}

}  // namespace

int lattice_command(const LatticeOptions& options, std::ostream& out, std::ostream& err) {
  std::optional<Scene> scene = load_selected_scene(options.scene, err);
  if (!scene) return kExitBadInput;
  if (options.members) scene->lattice.members = *options.members;
  if (options.seed) scene->lattice.seed = *options.seed;
  const std::optional<lattice::LatticeParams> params = lattice_params_of(*scene, err);
  if (!params) return kExitBadInput;
  const fs::path dir = options.out_dir.value_or(fs::path("out") / scene->name);
  const std::string command_line = result_relevant_command_line(options.command_line);
  const auto claim =
      claim_output_directory(dir, "lattice", options.resume ? ClaimMode::resume : ClaimMode::fresh, err);
  if (!claim) return kExitBadInput;

  const auto start = std::chrono::steady_clock::now();
  int code = kExitOk;
  const std::optional<lattice::EnsembleProfiles> ensemble =
      run_checkpointed_ensemble(*params, thread_count(options.threads),
                                {"silofill lattice", dir, dir, options.args, options.checkpoint_every,
                                 options.resume, false, checkpoint_binding(*scene)},
                                err, code);
  if (!ensemble) return code;
  const lattice::EnsembleProfiles& e = *ensemble;
  const double wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const EnsembleTotals totals = ensemble_totals(e);
  compare::write_csv(dir / "profiles.csv", profiles_table(*scene, e, command_line));
  const PileExchangeLaw law = pile_exchange_law(e, *params);
  compare::write_file_atomically(
      dir / "summary.json",
      lattice_summary_json(*scene, *params, e, totals, law, command_line).dump(2) + "\n");
  // The one output that differs between identical runs: kept out of summary.json so that the same seed
  // gives byte-identical outputs (issue 8).
  compare::write_file_atomically(dir / "timing.json", ordered_json{{"wall_seconds", wall_seconds},
                                                                   {"threads", thread_count(options.threads)},
                                                                   {"resumed", options.resume}}
                                                              .dump(2) +
                                                          "\n");
  std::vector<fs::path> written{dir / "profiles.csv", dir / "summary.json", dir / "timing.json"};
  if (options.plot)
    for (const fs::path& f : write_lattice_figures(dir, *scene, *params, e)) written.push_back(f);
  print_lattice(out, *scene, *params, e, totals, law, wall_seconds, written);
  remove_checkpoint(dir);  // complete: nothing left to resume
  if (totals.steady_members < static_cast<std::int64_t>(e.members.size()))
    fmt::print(err,
               "silofill lattice: warning: {} members never reached the steady state; feed more particles "
               "(lattice.particles)\n",
               e.members.size() - static_cast<std::size_t>(totals.steady_members));
  return kExitOk;
}

}  // namespace silofill::study
