#include "silofill/compare/model_selection.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace silofill::compare {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string strength(double margin) {
  if (!(margin >= 2.0)) return "not distinguished";
  if (margin < 4.0) return "weak";
  if (margin < 10.0) return "strong";
  return "decisive";
}

}  // namespace

ModelTable select_model(const std::vector<ModelCandidate>& candidates) {
  if (candidates.empty()) throw std::invalid_argument("select_model: no candidates");
  ModelTable t;
  int points = -1;
  double best_aic = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const ModelCandidate& c = candidates[i];
    if (c.k < 0) throw std::invalid_argument(fmt::format("select_model: '{}' has k < 0", c.name));
    ModelRow row;
    row.name = c.name;
    row.k = c.k;
    row.chi2 = c.chi2;
    row.dof = c.dof;
    row.chi2_per_dof = c.dof > 0 ? c.chi2 / c.dof : kNaN;
    row.aic = c.chi2 + 2.0 * c.k;
    row.valid = c.valid;
    row.note = c.note;
    if (c.valid) {
      if (!std::isfinite(c.chi2) || c.chi2 < 0.0)
        throw std::invalid_argument(fmt::format("select_model: '{}' has chi2 = {}", c.name, c.chi2));
      if (points >= 0 && c.k + c.dof != points)
        throw std::invalid_argument(
            fmt::format("select_model: '{}' was fitted to {} points, the others to {}: AIC compares fits to "
                        "the same data",
                        c.name, c.k + c.dof, points));
      points = c.k + c.dof;
      if (row.aic < best_aic) {
        best_aic = row.aic;
        t.best = static_cast<int>(i);
      }
    }
    t.rows.push_back(row);
  }
  double total = 0.0;
  for (ModelRow& r : t.rows) {
    r.delta_aic = r.valid ? r.aic - best_aic : kNaN;
    r.weight = r.valid ? std::exp(-0.5 * r.delta_aic) : 0.0;
    total += r.weight;
  }
  t.margin = t.best < 0 ? kNaN : std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    ModelRow& r = t.rows[i];
    if (total > 0.0) r.weight /= total;
    if (r.valid && static_cast<int>(i) != t.best) t.margin = std::min(t.margin, r.delta_aic);
  }
  return t;
}

const std::string& ModelTable::best_name() const {
  if (best < 0) throw std::logic_error("model table: no valid model");
  return rows[static_cast<std::size_t>(best)].name;
}

std::string ModelTable::verdict() const {
  if (best < 0) return "no valid model";
  if (!std::isfinite(margin)) return fmt::format("{} (the only valid model)", best_name());
  std::string runner;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].valid && static_cast<int>(i) != best && rows[i].delta_aic == margin) runner = rows[i].name;
  return fmt::format("{} by {:.3g} in AIC over {} ({})", best_name(), margin, runner, strength(margin));
}

ModelCandidate candidate(std::string name, const FitResult& fit) {
  ModelCandidate c;
  c.name = std::move(name);
  c.k = fit.k;
  c.chi2 = fit.chi2;
  c.dof = fit.dof;
  c.valid = fit.ok();
  c.note = std::string(to_string(fit.status));
  return c;
}

ModelTable velocity_form_table(const std::vector<RtFormFit>& fits) {
  std::vector<ModelCandidate> cs;
  for (const RtFormFit& f : fits) {
    ModelCandidate c;
    c.name = std::string(continuum::to_string(f.form));
    c.k = f.k;
    c.chi2 = f.chi2;
    c.dof = f.dof;
    c.valid = f.usable();
    c.note = f.status == RtFitStatus::ok
                 ? fmt::format("lambda = {:.4g} +- {:.2g}", f.lambda.value, f.lambda.error)
                 : std::string(to_string(f.status));
    cs.push_back(std::move(c));
  }
  return select_model(cs);
}

ModelTable closure_table(const ClosureFits& fits) {
  ModelCandidate a = candidate("closure A (power law)", fits.closure_a);
  ModelCandidate b = candidate("closure B (exponential)", fits.closure_b);
  a.note = fmt::format("r = {:.4g} +- {:.2g}", fits.closure_a.parameters(1), fits.closure_a.error(1));
  b.note = fmt::format("s = {:.4g} +- {:.2g}", fits.closure_b.parameters(1), fits.closure_b.error(1));
  return select_model({a, b});
}

std::string to_text(const ModelTable& t) {
  std::string out = fmt::format("{:<26} {:>3} {:>12} {:>5} {:>9} {:>12} {:>9} {:>7}  {}\n", "model", "k",
                                "chi2", "dof", "chi2/dof", "AIC", "dAIC", "weight", "note");
  for (const ModelRow& r : t.rows)
    out += fmt::format("{:<26} {:>3} {:>12.5g} {:>5} {:>9.4g} {:>12.5g} {:>9.4g} {:>7.3g}  {}{}\n", r.name,
                       r.k, r.chi2, r.dof, r.chi2_per_dof, r.aic, r.delta_aic, r.weight,
                       r.valid ? "" : "[invalid] ", r.note);
  out += "best: " + t.verdict() + "\n";
  return out;
}

}  // namespace silofill::compare
