// What a lattice estimate's accuracy costs in time (issue 7, `silofill bench lattice`). The statistical
// error of an ensemble estimate falls as 1/sqrt(t) in the time t spent on it, whether t buys more members
// or longer runs; a systematic error (the finite silo width, the transient, a rule variant) does not fall
// at all. Where the falling statistical error meets the systematic one, more time stops buying accuracy.
#pragma once

#include <limits>
#include <vector>

#include "silofill/compare/nonlinear_fit.hpp"

namespace silofill::compare {

struct ErrorLaw {
  int points = 0;  // the finite, positive (t, se) pairs used
  // k of se = c t^k by least squares in log-log (NaN with fewer than 3 points). The 1/sqrt(t) law is
  // k = -1/2. With member counts, each log se is weighted by its own uncertainty, 1/sqrt(2 (n - 1)) for an
  // error estimated from n members, and the error of k is the fit's; without, the points weigh the same and
  // the error of k is scaled by the scatter about the line.
  Measurement exponent{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  double chi2 = std::numeric_limits<double>::quiet_NaN();  // about the fitted line (weighted fits only)
  int degrees_of_freedom = 0;
  // c of the 1/sqrt(t) law se = c / sqrt(t): the geometric mean of se sqrt(t) over the points.
  double coefficient = std::numeric_limits<double>::quiet_NaN();
};

// members: empty, or the member count behind each se (at least 2). Throws std::invalid_argument when the
// lengths differ or a count is below 2.
ErrorLaw fit_error_law(const std::vector<double>& seconds, const std::vector<double>& se,
                       const std::vector<int>& members = {});

// The standard error the 1/sqrt(t) law predicts after `seconds`, and the time after which it predicts `se`.
double law_error(const ErrorLaw& law, double seconds);
double law_seconds(const ErrorLaw& law, double se);

struct SystematicShift {
  Measurement shift;      // variant - base, error sqrt(base.error^2 + variant.error^2)
  bool resolved = false;  // |shift| > 2 x its error
  // |shift| when resolved; otherwise the upper bound |shift| + 2 x its error.
  double size = std::numeric_limits<double>::quiet_NaN();
  // law_seconds(law, size): from then on the systematic error is larger than the statistical one. A lower
  // bound when the shift is not resolved.
  double takeover_seconds = std::numeric_limits<double>::quiet_NaN();
};

SystematicShift systematic_shift(const Measurement& base, const Measurement& variant, const ErrorLaw& law);

}  // namespace silofill::compare
