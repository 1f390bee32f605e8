#include "run_joint.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "silofill/study/support.hpp"

namespace silofill::study {

using nlohmann::ordered_json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ordered_json finite_or_null(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

// Where the fitted continuum lies off the lattice on [lo, hi): a column is off when its pull exceeds 3
// and its relative deviation exceeds 5 % (the issue's "within 3 sigma or 5 %").
struct Agreement {
  int columns = 0, off = 0;
  double worst_x = kNaN, worst_pull = kNaN, worst_relative = kNaN;
};

Agreement agreement(const std::vector<double>& x, const std::vector<double>& data,
                    const std::vector<double>& model, const std::vector<double>& pull, double lo, double hi) {
  Agreement a;
  double worst = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] < lo || x[i] >= hi || !std::isfinite(pull[i]) || !std::isfinite(model[i])) continue;
    ++a.columns;
    const double rel = std::abs(data[i] - model[i]) / std::abs(model[i]);
    if (std::abs(pull[i]) > 3 && rel > 0.05) ++a.off;
    if (std::abs(pull[i]) > worst) {
      worst = std::abs(pull[i]);
      a.worst_x = x[i];
      a.worst_pull = pull[i];
      a.worst_relative = (data[i] - model[i]) / model[i];
    }
  }
  return a;
}

std::string agreement_line(const char* what, const Agreement& a) {
  if (a.columns == 0) return fmt::format("- {}: no column to compare.\n", what);
  return fmt::format(
      "- {}: {} of {} columns off by more than 3σ and 5 %{}; the largest pull {:+.2f} at x = {:.1f} "
      "({:+.1f} %).\n",
      what, a.off, a.columns, a.off == 0 ? " (the continuum lies on the lattice there)" : "", a.worst_pull,
      a.worst_x, 100 * a.worst_relative);
}

std::string value_text(const compare::Measurement& m) {
  if (!std::isfinite(m.value)) return "—";
  return std::isfinite(m.error) ? fmt::format("{:.4g} ± {:.2g}", m.value, m.error)
                                : fmt::format("{:.4g}", m.value);
}

// A parameter as the report shows it: angles in degrees.
std::string parameter_text(const compare::JointFormFit& f, const std::string& name) {
  const compare::Measurement m = f.parameter(name);
  if (name.rfind("theta", 0) == 0)
    return fmt::format("{} = {}°", name, value_text({degrees(m.value), degrees(m.error)}));
  return fmt::format("{} = {}", name, value_text(m));
}

std::string forms_table(const compare::JointFit& j) {
  const bool mixture = !j.forms.empty() && j.forms.front().mixture;
  std::string md = fmt::format("| {} | parameters | χ² R / θ / J{} | χ²/dof | ΔAIC | solves | status |\n",
                               mixture ? "closure" : "velocity form", mixture ? " / f / Φ_dn" : "");
  md += "|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < j.forms.size(); ++k) {
    const compare::JointFormFit& f = j.forms[k];
    if (!f.ok) {
      md += fmt::format("| {} | — | — | — | — | {} | did not run: {} |\n", f.name, f.solves, f.note);
      continue;
    }
    std::string params;
    for (const std::string& n : f.fit.names) params += (params.empty() ? "" : ", ") + parameter_text(f, n);
    if (!mixture && f.form == compare::VelocityForm::constant) params += ", lambda = 0 (fixed)";
    std::string chi2 = fmt::format("{:.1f} / {:.1f} / {:.1f}", f.chi2_R, f.chi2_theta, f.chi2_J);
    if (mixture) chi2 += fmt::format(" / {:.1f} / {:.1f}", f.chi2_f, f.chi2_phi);
    const double dA = k < j.selection.rows.size() ? j.selection.rows[k].delta_aic : kNaN;
    md += fmt::format("| {} | {} | {} | {:.3g} | {} | {} | {}{} |\n", f.name, params, chi2,
                      f.fit.chi2_per_dof(), std::isfinite(dA) ? fmt::format("{:.1f}", dA) : "—", f.solves,
                      compare::to_string(f.fit.status), f.note.empty() ? "" : "; " + f.note);
  }
  return md;
}

std::string correlation_text(const compare::JointFormFit& f) {
  std::string md = "| |";
  for (const std::string& n : f.fit.names) md += " " + n + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < f.fit.names.size(); ++i) md += "---|";
  md += "\n";
  for (std::size_t i = 0; i < f.fit.names.size(); ++i) {
    md += "| " + f.fit.names[i] + " |";
    for (std::size_t k = 0; k < f.fit.names.size(); ++k)
      md += fmt::format(" {:+.2f} |",
                        f.correlation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)));
    md += "\n";
  }
  return md;
}

// R and R_moving held against the paper's v0 = 0.90 +- 0.01, a = 1.6 +- 0.2 and R proportional to x.
std::string definitions_text(const std::vector<compare::RDefinition>& defs) {
  if (defs.empty()) return {};
  std::string md =
      "\nWhat R counts, held against the paper (v = J/R_def = v0 − a/x on the profile window, horizontally "
      "and "
      "along the surface, J/(R_def cos θ); R_def = b x + c):\n\n"
      "| R counts | v0 | a | v0 along the surface | a along | χ²/dof of R = b x | c/b |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const compare::RDefinition& d : defs)
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", d.name, value_text(d.v0), value_text(d.a),
                      value_text(d.v0_along), value_text(d.a_along),
                      std::isfinite(d.proportional_chi2_per_dof)
                          ? fmt::format("{:.3g}", d.proportional_chi2_per_dof)
                          : std::string("—"),
                      value_text(d.offset));
  md += "| the paper (its R) | 0.90 ± 0.01 | 1.6 ± 0.2 | — | — | \"R ∝ x with reasonable precision\" | — |\n";
  for (const compare::RDefinition& d : defs)
    if (!d.note.empty()) md += fmt::format("\n{}: {}\n", d.name, d.note);
  if (defs.size() == 2) {
    // Which count is closer to the paper on each of its three statements (NaN counts as farther).
    auto closer = [&](double a0, double a1) {
      const bool f0 = std::isfinite(a0), f1 = std::isfinite(a1);
      if (!f0 && !f1) return std::string("neither (no estimate)");
      return (f0 && (!f1 || a0 <= a1)) ? std::string("R") : std::string("R_moving");
    };
    md += fmt::format(
        "\nCloser to the paper: v0 along the surface against 0.90: {}; a against 1.6 (horizontal): {}; R ∝ x "
        "(the smaller χ²/dof of R = b x): {}.\n",
        closer(std::abs(defs[0].v0_along.value - 0.9), std::abs(defs[1].v0_along.value - 0.9)),
        closer(std::abs(defs[0].a.value - 1.6), std::abs(defs[1].a.value - 1.6)),
        closer(defs[0].proportional_chi2_per_dof, defs[1].proportional_chi2_per_dof));
  }
  return md;
}

std::string mass_text(const compare::MassBalance& m) {
  std::string md = fmt::format(
      "\n## Mass balance of the rolling layer\n\nThe feed actually taken in the steady windows: Q_fed = "
      "{:.4g} "
      "grains per step (nominal Q = {:.4g}; the rest found the entry slot full). On the profile window "
      "(weighted least squares of flux = b x, shares of Q_fed x/L; fig3d):\n\n",
      m.Q_fed, m.Q_nominal);
  md += "| quantity | value |\n|---|---|\n";
  md += fmt::format("| rolling layer's flux J, share q | {} |\n", value_text(m.flux_share));
  md +=
      fmt::format("| fliers' flux JF, share | {} |\n",
                  std::isfinite(m.flier_share.value) ? value_text(m.flier_share)
                                                     : std::string("— (no fliers: lattice.flight_rows = 0)"));
  md += fmt::format("| mean J/R (R: every non-bulk grain within flight_rows of the top) | {} |\n",
                    value_text(m.v_kinematic));
  md += fmt::format("| mean Q_fed x/(L R), the speed v R = Q x/L asks for | {} |\n", value_text(m.v_mass));
  md += fmt::format("| movers among R's grains, mean R_moving/R | {} |\n", value_text(m.moving_share));
  md += fmt::format("| movers' horizontal speed, mean J/R_moving | {} |\n", value_text(m.v_moving));
  md += fmt::format("| movers' speed along the surface, mean J/(R_moving cos θ) | {} |\n",
                    value_text(m.v_moving_along));
  md += definitions_text(m.definitions);
  md +=
      "\nThe comparison uses R (every non-bulk grain of the rolling layer, resting ones included) "
      "and its flux J: the continuum's R is the rolling phase, whose grains all exchange with the pile, and "
      "the joint fit is fed with the flux that layer carries (q Q_fed), so R, J and θ are compared as the "
      "lattice measures them; the movers' R_moving is the paper's candidate for its R, held against its "
      "numbers above.\n";
  return md;
}

std::string consistency_text(const compare::Study& st) {
  return "\n## The theory's own consistency\n\nEach relation the theory says must hold, with both estimates "
         "from this run and the pull between them (the two are correlated, which the pull ignores: a guide, "
         "not a test at a stated level; holds |pull| < 2, tension 2–3, fails ≥ 3).\n\n" +
         compare::consistency_markdown(st.consistency);
}

}  // namespace

std::string joint_fit_section(const compare::Study& st, const lattice::EnsembleProfiles& e) {
  std::string md = "\n## The continuum fitted to the lattice (joint fit)\n\n";
  if (st.joint.forms.empty())
    return md + "Not run: " + st.joint_note + "\n" + mass_text(st.mass) + consistency_text(st);
  const compare::JointFit& j = st.joint;
  const bool mixture = j.forms.front().mixture;
  md += fmt::format(
      "One model fitted once: the continuum's steady state ({}) fitted to R ({} columns), θ ({} columns, "
      "every slope-window-th) and J ({} columns){} together on x ∈ [{:.1f}, {:.1f}], θ = arctan(dh/dx) on "
      "both sides, fed with the flux q Q_fed its rolling layer carries (docs/compare.md). {} model solves "
      "(their wall time: timing.json).\n\n",
      mixture
          ? "constant angles θ_up, θ_dn, v = v0 + λ(θ − θ_up); closure A: its exact steady state, the "
            "paper's "
            "Eqs. 4–7 with r = γψL/(qQ) and θ = θ_dn + ψf − qQ/(γL); closure B: Newton"
          : "Newton for the constant and conservative forms, the R_t equation with the pinned exchange for "
            "paper and minus",
      j.points_R, j.points_theta, j.points_J,
      mixture ? fmt::format(", f = R_up/R ({} columns) and Φ_dn ({} columns)", j.points_f, j.points_phi)
              : std::string(),
      j.x_lo, j.x_hi, j.solves);
  md += forms_table(j);
  const compare::JointFormFit* b = j.best_fit();
  if (!b) return md + "\nNo form converged.\n" + mass_text(st.mass) + consistency_text(st);
  md += fmt::format(
      "\nBest by AIC: {}. Errors: {}. The χ² counts the points as independent (the "
      "windowed θ and neighbouring R, J are not), so χ²/dof above 1 is partly that.\n\n",
      j.selection.verdict(), b->errors_from);
  md += "Correlation of the best form's parameters:\n\n" + correlation_text(*b);
  md +=
      "\nWhere the fitted continuum lies off the lattice on the outer region [0.5 L, 0.9 L) (figures "
      "fig3a–fig3d, pulls under each):\n\n";
  md += agreement_line("R", agreement(e.x, e.R, b->model.R, b->pull_R, 0.5 * st.L, 0.9 * st.L));
  md += agreement_line("θ", agreement(e.x, e.theta, b->model.theta, b->pull_theta, 0.5 * st.L, 0.9 * st.L));
  md += agreement_line("J", agreement(e.x, e.J, b->model.J, b->pull_J, 0.5 * st.L, 0.9 * st.L));
  if (b->mixture) {
    md += agreement_line("f", agreement(e.x, st.joint_data.f, b->model.f, b->pull_f, 0.5 * st.L, 0.9 * st.L));
    md += agreement_line(
        "Φ_dn", agreement(e.x, e.species.phi_dn, b->model.phi_dn, b->pull_phi, 0.5 * st.L, 0.9 * st.L));
  }
  return md + mass_text(st.mass) + consistency_text(st);
}

nlohmann::ordered_json joint_fit_json(const compare::Study& st) {
  ordered_json j = ordered_json::object();
  j["note"] = st.joint_note;
  j["window"] = ordered_json::array({st.joint.x_lo, st.joint.x_hi});
  j["points"] = {{"R", st.joint.points_R},
                 {"theta", st.joint.points_theta},
                 {"J", st.joint.points_J},
                 {"f", st.joint.points_f},
                 {"phi_dn", st.joint.points_phi}};
  j["Q_fed"] = st.joint.Q;
  j["solves"] = st.joint.solves;
  j["best"] = st.joint.best_fit() ? ordered_json(st.joint.best_fit()->name) : ordered_json(nullptr);
  ordered_json forms = ordered_json::array();
  for (const compare::JointFormFit& f : st.joint.forms) {
    ordered_json r = {{"model", f.name}, {"ran", f.ok}, {"note", f.note}};
    if (f.ok) {
      ordered_json p = ordered_json::object();
      for (const std::string& n : f.fit.names) {
        const compare::Measurement m = f.parameter(n);
        p[n] = {{"value", finite_or_null(m.value)}, {"err", finite_or_null(m.error)}};
      }
      r["parameters"] = p;
      r["errors_from"] = f.errors_from;
      r["status"] = std::string(compare::to_string(f.fit.status));
      r["chi2"] = {{"R", f.chi2_R}, {"theta", f.chi2_theta}, {"J", f.chi2_J}};
      if (f.mixture) {
        r["chi2"]["f"] = f.chi2_f;
        r["chi2"]["phi_dn"] = f.chi2_phi;
      }
      r["chi2_per_dof"] = finite_or_null(f.fit.chi2_per_dof());
      r["aic"] = finite_or_null(f.fit.aic);
      ordered_json c = ordered_json::array();
      for (Eigen::Index a = 0; a < f.correlation.rows(); ++a) {
        ordered_json row = ordered_json::array();
        for (Eigen::Index k = 0; k < f.correlation.cols(); ++k)
          row.push_back(finite_or_null(f.correlation(a, k)));
        c.push_back(row);
      }
      r["correlation"] = c;
    }
    r["solves"] = f.solves;
    forms.push_back(r);
  }
  j["forms"] = forms;
  return j;
}

}  // namespace silofill::study
