#include "silofill/compare/error_time.hpp"

#include <cmath>
#include <stdexcept>

#include "silofill/compare/linear_fit.hpp"

namespace silofill::compare {

ErrorLaw fit_error_law(const std::vector<double>& seconds, const std::vector<double>& se,
                       const std::vector<int>& members) {
  if (seconds.size() != se.size() || (!members.empty() && members.size() != se.size()))
    throw std::invalid_argument("fit_error_law: seconds, se and members differ in length");
  for (int n : members)
    if (n < 2) throw std::invalid_argument("fit_error_law: an error needs at least 2 members");
  std::vector<double> log_t, log_se, sigma;
  double log_c = 0;
  for (std::size_t i = 0; i < seconds.size(); ++i)
    if (std::isfinite(seconds[i]) && seconds[i] > 0 && std::isfinite(se[i]) && se[i] > 0) {
      log_t.push_back(std::log(seconds[i]));
      log_se.push_back(std::log(se[i]));
      log_c += log_se.back() + 0.5 * log_t.back();
      if (!members.empty()) sigma.push_back(1.0 / std::sqrt(2.0 * (members[i] - 1)));
    }
  ErrorLaw law;
  law.points = static_cast<int>(log_t.size());
  if (law.points == 0) return law;
  law.coefficient = std::exp(log_c / law.points);
  if (law.points >= 3) {
    try {
      // Without sigma, fit_line scales the covariance by chi2/dof.
      const LinearFit fit = fit_line(log_t, log_se, sigma);
      law.exponent = {fit.parameters(1), fit.error(1)};
      law.degrees_of_freedom = fit.degrees_of_freedom;
      if (!sigma.empty()) law.chi2 = fit.chi2;
    } catch (const std::invalid_argument&) {
      // every point at one time: the exponent is undefined
    }
  }
  return law;
}

double law_error(const ErrorLaw& law, double seconds) { return law.coefficient / std::sqrt(seconds); }

double law_seconds(const ErrorLaw& law, double se) {
  const double ratio = law.coefficient / se;
  return ratio * ratio;
}

SystematicShift systematic_shift(const Measurement& base, const Measurement& variant, const ErrorLaw& law) {
  SystematicShift s;
  s.shift = {variant.value - base.value, std::hypot(base.error, variant.error)};
  if (!std::isfinite(s.shift.value) || !std::isfinite(s.shift.error)) return s;
  s.resolved = std::abs(s.shift.value) > 2 * s.shift.error;
  s.size = s.resolved ? std::abs(s.shift.value) : std::abs(s.shift.value) + 2 * s.shift.error;
  if (s.size > 0) s.takeover_seconds = law_seconds(law, s.size);
  return s;
}

}  // namespace silofill::compare
