#include "silofill/continuum/rt_equation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace silofill::continuum {

double RtProblem::reduced_coefficient() const {
  switch (form) {
    case RtForm::paper:
      return kappa();
    case RtForm::minus:
      return -kappa();
    case RtForm::conservative:
      return 0.0;
  }
  return 0.0;
}

Root solve_rt(const RtProblem& p, double x) {
  const double eta = x / p.L;
  const double scale = p.Q / p.v0;  // R = rho Q / v0
  if (p.form == RtForm::conservative) {
    const double rho = eta + p.kappa();
    if (!(rho > 0.0) || !std::isfinite(rho))
      return {std::numeric_limits<double>::quiet_NaN(), RootStatus::no_solution};
    return {rho * scale, RootStatus::ok};
  }
  Root root = solve_log_equation(p.reduced_coefficient(), eta);
  if (root.status == RootStatus::ok) root.value *= scale;
  return root;
}

double rt_turning_point_x(const RtProblem& p) {
  if (p.form == RtForm::conservative) return std::max(0.0, -p.lambda / p.gamma);
  return std::max(0.0, log_equation_turning_point(p.reduced_coefficient()) * p.L);
}

}  // namespace silofill::continuum
