#include "run_summary.hpp"

#include <cmath>
#include <limits>

#include "pile_exchange_law.hpp"
#include "run_constancy.hpp"
#include "run_events.hpp"
#include "run_joint.hpp"
#include "silofill/study/build_info.hpp"
#include "silofill/study/support.hpp"

namespace silofill::study {

using nlohmann::ordered_json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ordered_json measurement_json(double value, double error) {
  return {{"value", std::isfinite(value) ? ordered_json(value) : ordered_json(nullptr)},
          {"err", std::isfinite(error) ? ordered_json(error) : ordered_json(nullptr)}};
}

ordered_json finite_or_null(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json table_json(const compare::ModelTable& t) {
  ordered_json rows = ordered_json::array();
  for (const compare::ModelRow& r : t.rows)
    rows.push_back({{"model", r.name},
                    {"k", r.k},
                    {"chi2", finite_or_null(r.chi2)},
                    {"dof", r.dof},
                    {"chi2_per_dof", finite_or_null(r.chi2_per_dof)},
                    {"aic", finite_or_null(r.aic)},
                    {"delta_aic", finite_or_null(r.delta_aic)},
                    {"weight", finite_or_null(r.weight)},
                    {"valid", r.valid},
                    {"note", r.note}});
  ordered_json j = {{"rows", rows}};
  j["best"] = t.best >= 0 ? ordered_json(t.best_name()) : ordered_json(nullptr);
  j["verdict"] = t.best >= 0 ? t.verdict() : std::string("no valid model");
  return j;
}

void add_provenance(ordered_json& s, const RunRecord& run) {
  s["silofill"] = {{"version", version()}, {"git", git_describe()}, {"command", run.command_line}};
  s["scene"] = {{"name", run.scene.name}, {"source", run.scene.source}};
  s["seed"] = run.scene.lattice.seed;
  s["members"] = run.study.members;
  s["events"] = event_counts_json(run.ensemble);
}

ordered_json target_json(const RunRecord& run) {
  ordered_json t = {{"reached", run.targeted.reached},
                    {"targets", ordered_json::object()},
                    {"rounds", ordered_json::array()}};
  for (const Target& x : run.targets) t["targets"][x.quantity + "_err"] = x.value;
  for (const TargetRound& round : run.targeted.rounds) {
    ordered_json row = {{"members", round.members}};
    for (std::size_t k = 0; k < run.targets.size(); ++k)
      row[run.targets[k].quantity + "_err"] = finite_or_null(round.errors[k]);
    t["rounds"].push_back(row);
  }
  return t;
}

void add_exponent(ordered_json& s, const RunRecord& run) {
  const compare::Study& st = run.study;
  const Headline& r = headline_named(run.heads, "r");
  s["r"] = finite_or_null(r.fit.value);
  s["r_err"] = finite_or_null(r.best().error);
  s["r_err_fit"] = finite_or_null(r.fit.error);
  s["r_err_scaled"] = finite_or_null(st.mix.ok ? st.mix.exponent.r_scaled.error : kNaN);
  s["r_range"] = st.mix.ok ? ordered_json::array({st.mix.exponent.range.x_lo, st.mix.exponent.range.x_hi})
                           : ordered_json(nullptr);
  s["r_range_reason"] = st.mixture ? st.mix.exponent.range.reason : std::string("one species");
  const bool fw = st.mixture && st.mix.fixed_window_ok;
  const compare::MixtureExponentFit& fwf = st.mix.fixed_window;
  s["r_fixed_window"] = finite_or_null(fw ? fwf.r.value : kNaN);
  s["r_fixed_window_err"] = finite_or_null(fw ? fwf.r.error : kNaN);
  s["r_fixed_window_chi2_per_dof"] = finite_or_null(fw ? fwf.global.chi2_per_dof() : kNaN);
  s["r_fixed_window_range"] =
      fw ? ordered_json::array({fwf.range.x_lo, fwf.range.x_hi}) : ordered_json(nullptr);
  if (st.mixture) s["r_constancy"] = constancy_json(st.mix);
}

void add_angles(ordered_json& s, const RunRecord& run) {
  const compare::OneSpeciesStudy& one = run.study.one;
  const lattice::EnsembleProfiles& e = run.ensemble;
  s["theta_rep_deg"] = finite_or_null(headline_named(run.heads, "theta_rep_deg").fit.value);
  s["theta_rep_deg_err"] = finite_or_null(headline_named(run.heads, "theta_rep_deg").best().error);
  // The lattice's own angle of the outer region (the slope of h there), beside the extrapolated theta_rep.
  s["theta_outer_slope_deg"] = finite_or_null(degrees(e.theta_rep));
  s["theta_outer_slope_deg_err"] = finite_or_null(degrees(e.theta_rep_err));
  // The exchange law's theta_rep, the angle at which the exchange vanishes (docs/calibration.md).
  s["exchange_law"] = exchange_law_json(pile_exchange_law(e, run.params));
  s["outer_region"] = {{"x", ordered_json::array({one.outer_lo, one.outer_hi})},
                       {"found", one.region.found},
                       {"p_value", finite_or_null(one.region.p_value)},
                       {"reason", one.region.reason}};
}

ordered_json lambda_json(const RunRecord& run) {
  const compare::OneSpeciesStudy& one = run.study.one;
  ordered_json lambda = ordered_json::object();
  if (one.rt.empty())
    for (const char* form : {"paper", "minus", "conservative"})
      lambda[form] = {{"value", nullptr},
                      {"err", nullptr},
                      {"err_fit", nullptr},
                      {"status", "not fitted"},
                      {"message", "see notes"}};
  for (std::size_t f = 0; f < one.rt.size(); ++f) {
    const compare::RtFormFit& rf = one.rt[f];
    const Headline& h = run.heads[4 + f];
    lambda[std::string(continuum::to_string(rf.form))] = {
        {"value", finite_or_null(rf.lambda.value)},
        {"err", finite_or_null(h.best().error)},
        {"err_fit", finite_or_null(rf.lambda.error)},
        {"status", std::string(compare::to_string(rf.status))},
        {"message", rf.message}};
  }
  return lambda;
}

void add_rates(ordered_json& s, const RunRecord& run) {
  const compare::Study& st = run.study;
  const auto head = [&](const char* name) -> const Headline& { return headline_named(run.heads, name); };
  s["gamma"] = finite_or_null(head("gamma").fit.value);
  s["gamma_err"] = finite_or_null(head("gamma").best().error);
  s["lambda"] = lambda_json(run);
  s["lambda_from_velocity"] = measurement_json(st.one.lambda_velocity.value, st.one.lambda_velocity.error);
  s["v0"] = finite_or_null(head("v0").fit.value);
  s["v0_err"] = finite_or_null(head("v0").best().error);
  s["a"] = finite_or_null(head("a").fit.value);
  s["a_err"] = finite_or_null(head("a").best().error);
  s["errors"] = st.bootstrap.resamples > 0
                    ? "bootstrap over members (*_err); *_err_fit from the ensemble errors"
                    : "fit errors from the ensemble standard errors (no bootstrap)";
  s["model_selection"] = {
      {"velocity_forms", table_json(st.one.velocity_forms)},
      {"closures", st.mix.closures_ok ? table_json(st.mix.closure_table) : ordered_json(nullptr)}};
}

ordered_json paper_comparison_json(const RunRecord& run) {
  ordered_json paper = ordered_json::array();
  for (const Reference& ref : run.refs) {
    ordered_json j = {{"quantity", ref.name},
                      {"paper", finite_or_null(ref.value)},
                      {"paper_err", finite_or_null(ref.error)},
                      {"source", ref.source}};
    for (const Headline& h : run.heads)
      if (h.name == ref.name || (ref.name == "lambda" && h.name == "lambda_paper")) {
        j["ours"] = finite_or_null(h.fit.value);
        j["ours_err"] = finite_or_null(h.best().error);
        j["deviation_sigma"] = finite_or_null(deviation_sigmas(h.best(), ref));
      }
    paper.push_back(j);
  }
  return paper;
}

void add_mixture_checks(ordered_json& s, const compare::Study& st) {
  if (!st.mixture || !st.mix.ok) return;
  s["phi_comparison"] = {{"chi2", st.mix.phi.chi2},
                         {"chi2_closed_form", st.mix.phi.chi2_closed},
                         {"points", st.mix.phi.points},
                         {"p_value", finite_or_null(st.mix.phi.p_value())}};
  if (st.mix.flux_ok)
    s["flux_check"] = {
        {"flux_chi2_per_dof", finite_or_null(st.mix.flux_linearity.proportional.chi2_per_dof())},
        {"R_chi2_per_dof", finite_or_null(st.mix.R_linearity.proportional.chi2_per_dof())}};
}

}  // namespace

ordered_json run_summary_json(const RunRecord& run, const std::vector<std::string>& outputs) {
  const compare::Study& st = run.study;
  ordered_json s;
  add_provenance(s, run);
  if (!run.targets.empty()) s["target"] = target_json(run);
  add_exponent(s, run);
  add_angles(s, run);
  add_rates(s, run);
  s["paper_comparison"] = paper_comparison_json(run);
  add_mixture_checks(s, st);
  s["continuum"] = {{"ok", st.overlay.ok}, {"steady", st.overlay.steady}, {"note", st.overlay.note}};
  s["joint_fit"] = joint_fit_json(st);
  s["mass_balance"] = {
      {"Q_nominal", st.mass.Q_nominal},
      {"Q_fed", st.mass.Q_fed},
      {"moving_share", measurement_json(st.mass.moving_share.value, st.mass.moving_share.error)},
      {"v_moving", measurement_json(st.mass.v_moving.value, st.mass.v_moving.error)},
      {"v_moving_along", measurement_json(st.mass.v_moving_along.value, st.mass.v_moving_along.error)},
      {"flux_share", measurement_json(st.mass.flux_share.value, st.mass.flux_share.error)},
      {"flier_share", measurement_json(st.mass.flier_share.value, st.mass.flier_share.error)},
      {"v_kinematic", measurement_json(st.mass.v_kinematic.value, st.mass.v_kinematic.error)},
      {"v_mass", measurement_json(st.mass.v_mass.value, st.mass.v_mass.error)}};
  ordered_json definitions = ordered_json::array();
  for (const compare::RDefinition& d : st.mass.definitions)
    definitions.push_back({{"R", d.name},
                           {"v0", measurement_json(d.v0.value, d.v0.error)},
                           {"a", measurement_json(d.a.value, d.a.error)},
                           {"v0_along", measurement_json(d.v0_along.value, d.v0_along.error)},
                           {"a_along", measurement_json(d.a_along.value, d.a_along.error)},
                           {"proportional_chi2_per_dof", finite_or_null(d.proportional_chi2_per_dof)},
                           {"offset", measurement_json(d.offset.value, d.offset.error)},
                           {"note", d.note}});
  s["mass_balance"]["r_definitions"] = definitions;
  ordered_json consistency = ordered_json::array();
  for (const compare::ConsistencyRow& r : st.consistency)
    consistency.push_back({{"relation", r.relation},
                           {"first", r.first_name},
                           {"first_value", measurement_json(r.first.value, r.first.error)},
                           {"second", r.second_name},
                           {"second_value", measurement_json(r.second.value, r.second.error)},
                           {"pull", finite_or_null(r.pull)},
                           {"verdict", r.verdict}});
  s["consistency"] = consistency;
  ordered_json notes = ordered_json::array();
  for (const std::string& n : st.one.notes) notes.push_back(n);
  for (const std::string& n : st.mix.notes) notes.push_back(n);
  s["notes"] = notes;
  s["parameters"] = resolved_parameters_json(run.scene);
  s["outputs"] = outputs;
  return s;
}

}  // namespace silofill::study
