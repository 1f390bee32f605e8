#include "silofill/continuum/rt_reference.hpp"

#include <boost/math/tools/roots.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

namespace silofill::continuum {
namespace {

using Real = boost::multiprecision::cpp_bin_float_50;

}  // namespace

Root solve_log_equation_reference(double c_in, double eta_in) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(c_in) || !std::isfinite(eta_in) || !(eta_in > 0.0))
    return {kNaN, RootStatus::no_solution};
  if (c_in == 0.0) return {eta_in, RootStatus::ok};

  const Real c = c_in;
  const Real eta = eta_in;
  auto G = [&](const Real& t) { return Real(exp(t) + c * t - eta); };

  Real lo, hi;
  if (c > 0) {
    // G increases from -inf to +inf: expand a bracket around ln(eta) by doubling steps.
    hi = log(eta) + 1;
    for (Real step = 1; G(hi) <= 0; step *= 2) hi += step;
    lo = hi - 1;
    for (Real step = 1; G(lo) >= 0; step *= 2) lo -= step;
  } else {
    // Physical branch t >= ln k, where G increases from its minimum eta* - eta.
    lo = log(-c);
    const Real g_lo = G(lo);
    if (g_lo > 0) return {kNaN, RootStatus::no_solution};
    if (g_lo == 0) return {-c_in, RootStatus::ok};
    hi = lo + 1;
    for (Real step = 1; G(hi) <= 0; step *= 2) hi += step;
  }

  std::uintmax_t max_iterations = 500;
  const auto bracket = boost::math::tools::toms748_solve(
      G, lo, hi, boost::math::tools::eps_tolerance<Real>(150), max_iterations);
  const Real t = (bracket.first + bracket.second) / 2;
  return {static_cast<double>(exp(t)), RootStatus::ok};
}

}  // namespace silofill::continuum
