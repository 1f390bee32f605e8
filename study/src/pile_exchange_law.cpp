#include "pile_exchange_law.hpp"

#include <fmt/format.h>

#include <cmath>

#include "silofill/study/support.hpp"

namespace silofill::study {

nlohmann::ordered_json exchange_law_json(const PileExchangeLaw& law) {
  if (!law.fit) return {{"fitted", false}, {"why_not", law.why_not}};
  const compare::ExchangeLawFit& f = *law.fit;
  return {{"fitted", true},
          {"theta_rep_deg", degrees(f.theta_rep.value)},
          {"theta_rep_deg_err", degrees(f.theta_rep.error)},
          {"K", f.K.value},
          {"K_err", f.K.error},
          {"gamma", f.gamma.value},
          {"gamma_err", f.gamma.error},
          {"chi2_per_dof", law.errors_from_scatter ? std::nan("") : f.chi2_per_dof()},
          {"errors", law.errors_from_scatter ? "from the scatter about the law (unit weights: one member, or "
                                               "a column without a positive standard error)"
                                             : "standard errors over the members"},
          {"points", f.fit.points},
          {"window", {f.x_lo, f.x_hi}},
          {"meaning",
           "theta(x) = theta_rep - K/R(x) fitted over the window (every slope_window-th column): the local "
           "exchange law gamma R (theta_rep - theta) = Q/L of a uniformly rising pile, K = (Q/L)/gamma; "
           "theta_rep is the angle where the exchange vanishes, gamma the grains exchanged per rolling "
           "grain, step and radian"}};
}

}  // namespace silofill::study
