#include "silofill/continuum/theory_profiles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "silofill/continuum/height_profile.hpp"
#include "silofill/continuum/mixture.hpp"
#include "silofill/continuum/monodisperse.hpp"
#include "silofill/continuum/rt_equation.hpp"

namespace silofill::continuum {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RtProblem rt_problem(const TheoryParams& p) {
  return RtProblem{p.Q, p.L, p.v0, p.lambda, p.gamma, p.lambda == 0.0 ? RtForm::conservative : p.rt_form};
}

// The surface angle at x, given the rolling layer there.
double angle_at(const TheoryParams& p, double R, double f_up) {
  if (p.mixture) return closure_a_theta(f_up, p.mixture->theta_up, p.mixture->theta_dn, p.Q, p.gamma, p.L);
  if (p.flow == FlowModel::thick) return thick_flow_theta(p.theta_n, p.Q, p.gamma, p.L);
  return thin_flow_theta_from_R(R, p.theta_rep, p.Q, p.gamma, p.L);
}

}  // namespace

TheoryProfiles compute_theory_profiles(const TheoryParams& p) {
  TheoryProfiles out;
  const RtProblem rt = rt_problem(p);
  out.turning_point_x = rt_turning_point_x(rt);
  if (p.mixture) {
    const double psi = p.mixture->theta_up - p.mixture->theta_dn;
    out.r = p.mixture->r.value_or(closure_a_exponent(p.gamma, psi, p.L, p.Q));
  }

  // f_up at x for a mixture (0 for one species): also needed inside the height quadrature.
  auto f_up_at = [&](double x) {
    return p.mixture ? mixture_fractions(x, p.L, p.mixture->Q_up, p.mixture->Q_dn, out.r).f_up : 0.0;
  };
  auto theta_at = [&](double x) {
    const Root R = solve_rt(rt, x);
    return R.status == RootStatus::ok ? angle_at(p, R.value, f_up_at(x)) : kNaN;
  };

  const int n = p.points;
  for (int i = 0; i < n; ++i) {
    // x_i = x_min + i (L - x_min)/(n - 1), with the last point exactly L
    const double x = i == n - 1 ? p.L : p.x_min + (p.L - p.x_min) * i / (n - 1);
    const Root R = solve_rt(rt, x);
    out.x.push_back(x);
    out.status.push_back(R.status);
    out.R.push_back(R.value);
    const double f_up = f_up_at(x);
    const double theta = R.status == RootStatus::ok ? angle_at(p, R.value, f_up) : kNaN;
    out.theta.push_back(theta);
    out.v.push_back(p.flow == FlowModel::thick ? p.v0 : p.v0 + p.lambda * (theta - p.theta_rep));
    if (p.mixture) {
      const MixtureFractions m = mixture_fractions(x, p.L, p.mixture->Q_up, p.mixture->Q_dn, out.r);
      out.R_up.push_back(R.value * m.f_up);
      out.R_dn.push_back(R.value * m.f_dn);
      out.phi_up.push_back(m.phi_up);
      out.phi_dn.push_back(m.phi_dn);
    }
  }
  // Heights exist only above the turning point; nudge past it so the quadrature never samples x*.
  const double x_defined = out.turning_point_x > 0.0 ? std::nextafter(out.turning_point_x, p.L) : 0.0;
  double first_defined = p.L;
  for (std::size_t i = 0; i < out.x.size(); ++i)
    if (out.status[i] == RootStatus::ok) {
      first_defined = out.x[i];
      break;
    }
  out.h = height_from_angle(theta_at, out.x, p.L, p.slope, std::max(x_defined, first_defined));
  return out;
}

}  // namespace silofill::continuum
