// Model selection by Akaike's criterion over fits to the same data: a table of (model, k, chi2, dof,
// chi2/dof, AIC, Delta AIC, Akaike weight) and the best model with its margin.
//
// AIC = chi2 + 2k (Gaussian errors of known sigma; the constant -2 ln L - chi2 is the same for every model on
// the same data and is dropped, so only differences mean anything). Delta_i = AIC_i - AIC_min; Akaike weight
// w_i = exp(-Delta_i/2) / sum_j exp(-Delta_j/2). The margin is the runner-up's Delta. Words for the margin
// follow Burnham & Anderson ("Model Selection and Multimodel Inference", 2002, §2.6): < 2 "not
// distinguished", 2-4 "weak", 4-10 "strong", > 10 "decisive".
#pragma once

#include <string>
#include <vector>

#include "silofill/compare/mixture_exponent.hpp"
#include "silofill/compare/nonlinear_fit.hpp"
#include "silofill/compare/rt_transform_fit.hpp"

namespace silofill::compare {

struct ModelCandidate {
  std::string name;
  int k = 0;
  double chi2 = 0.0;
  int dof = 0;
  bool valid = true;  // false: shown in the table but never selected (e.g. an R_t form without a solution)
  std::string note;
};

struct ModelRow {
  std::string name;
  int k = 0;
  double chi2 = 0.0;
  int dof = 0;
  double chi2_per_dof = 0.0;  // NaN for dof = 0
  double aic = 0.0;
  double delta_aic = 0.0;  // AIC - AIC of the best valid model (NaN for invalid rows)
  double weight = 0.0;     // Akaike weight among the valid rows (0 for invalid ones)
  bool valid = true;
  std::string note;
};

struct ModelTable {
  std::vector<ModelRow> rows;  // in the order given
  int best = -1;               // index into rows; -1 when no row is valid
  double margin = 0.0;         // Delta AIC of the runner-up (infinity with one valid row, NaN with none)
  const std::string& best_name() const;  // throws std::logic_error when there is no valid row
  std::string verdict() const;           // e.g. "paper by 12.3 in AIC over conservative (decisive)"
};

// Throws std::invalid_argument for an empty list, k < 0, non-finite chi2 of a valid candidate, or candidates
// fitted to different numbers of points (k + dof must agree among the valid ones).
ModelTable select_model(const std::vector<ModelCandidate>& candidates);

ModelCandidate candidate(std::string name, const FitResult& fit);

// The velocity-correction forms (paper, minus, conservative) from fit_rt_forms; a form with status
// no_solution or not_converged is listed as invalid, one at_lambda_bound as valid with a note.
ModelTable velocity_form_table(const std::vector<RtFormFit>& fits);

// Exchange closures A (power law) and B (exponential) from fit_closures.
ModelTable closure_table(const ClosureFits& fits);

// A fixed-width text rendering for reports.
std::string to_text(const ModelTable& table);

}  // namespace silofill::compare
