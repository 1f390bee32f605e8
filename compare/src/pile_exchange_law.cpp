#include "silofill/compare/pile_exchange_law.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace silofill::compare {

PileExchangeLaw pile_exchange_law(const lattice::EnsembleProfiles& e, double L, double Q, int stride) {
  const double u = Q / L;
  // No steady member leaves the profile without an angle: say that, not which array entry is NaN.
  for (std::size_t i = 0; i < e.x.size(); ++i)
    if (e.x[i] >= 0.1 * L && e.x[i] <= 0.9 * L && !(std::isfinite(e.theta[i]) && std::isfinite(e.R[i])))
      return {std::nullopt, false,
              fmt::format("no steady profile at x = {:.4g} (no member reached the steady state there: "
                          "feed more particles, lattice.particles)",
                          e.x[i])};
  // One member has no standard errors, and a few members can give a column a zero one (identical windowed
  // slopes): then the fit takes its errors from the scatter.
  bool scatter = e.members.size() < 2;
  for (std::size_t i = 0; i < e.x.size() && !scatter; ++i)
    if (e.x[i] >= 0.1 * L && e.x[i] <= 0.9 * L && !(e.theta_err[i] > 0.0 && std::isfinite(e.theta_err[i])))
      scatter = true;
  const std::vector<double> none;
  ExchangeLawFit f;
  try {
    f = fit_exchange_law(e.x, e.theta, scatter ? none : e.theta_err, e.R, scatter ? none : e.R_err, u,
                         0.1 * L, 0.9 * L, stride);
  } catch (const std::invalid_argument& ex) {
    return {std::nullopt, false, ex.what()};
  }
  // A law with no deficit, or with an angle that is no slope, does not describe this pile: say so rather
  // than report its numbers as an angle of repose.
  if (!(f.K.value > 0.0))
    return {std::nullopt, false,
            fmt::format("the law does not describe this pile: K = {:.3g} <= 0 over [{:.4g}, {:.4g}] "
                        "(the slope does not fall where R is small)",
                        f.K.value, f.x_lo, f.x_hi)};
  if (!(f.theta_rep.value > 0.0 && f.theta_rep.value < std::numbers::pi / 2))
    return {std::nullopt, false,
            fmt::format("the law does not describe this pile: theta_rep = {:.4g} deg is not a slope angle",
                        f.theta_rep.value * 180.0 / std::numbers::pi)};
  return {f, f.errors_from_scatter, {}};
}

}  // namespace silofill::compare
