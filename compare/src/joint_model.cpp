// The model function of the joint fit (joint_fit.hpp): the continuum's steady state at trial parameters,
// sampled at the lattice's columns.
#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "silofill/compare/joint_fit.hpp"
#include "silofill/continuum/mixture.hpp"
#include "silofill/continuum/pde/pde_params.hpp"
#include "silofill/continuum/pde/profiles.hpp"
#include "silofill/continuum/pde/steady.hpp"
#include "silofill/continuum/rt_equation.hpp"

namespace silofill::compare {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kHalfPi = 1.57079632679489661923;

// Linear interpolation of (xs, ys), ascending xs, at each x (NaN outside [xs.front(), xs.back()]).
std::vector<double> resample(const std::vector<double>& xs, const std::vector<double>& ys,
                             const std::vector<double>& x) {
  std::vector<double> out(x.size(), kNaN);
  std::size_t k = 1;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (xs.size() < 2 || x[i] < xs.front() || x[i] > xs.back()) continue;
    while (k + 1 < xs.size() && xs[k] < x[i]) ++k;
    const double t = (x[i] - xs[k - 1]) / (xs[k] - xs[k - 1]);
    out[i] = ys[k - 1] + t * (ys[k] - ys[k - 1]);
  }
  return out;
}

// h(x) = the integral of tan(theta) from the pouring side down (trapezoids between the columns), 0 at the
// last column (only differences are compared); NaN from the first column down whose angle is not a slope
// (theta <= -pi/2: the theory's wall zone).
std::vector<double> height_of(const std::vector<double>& x, const std::vector<double>& theta) {
  const std::size_t n = x.size();
  std::vector<double> h(n, kNaN);
  if (n == 0 || !(theta[n - 1] > -kHalfPi)) return h;
  h[n - 1] = 0.0;
  for (std::size_t i = n - 1; i-- > 0;) {
    if (!(theta[i] > -kHalfPi)) break;
    h[i] = h[i + 1] - 0.5 * (std::tan(theta[i]) + std::tan(theta[i + 1])) * (x[i + 1] - x[i]);
  }
  return h;
}

// The Newton steady state of the surface-flow equations (conservative advection, N = cells_per_column L;
// the closure matters for two species only), at the points where the scheme's values live. A solve that
// fails or does not settle within the step budget puts the parameters outside the model's domain.
continuum::pde::PdeProfiles steady_profiles(const continuum::TheoryParams& th,
                                            continuum::pde::Closure closure, int cells_per_column,
                                            long step_budget) {
  continuum::pde::PdeParams pde;
  pde.method = continuum::pde::Method::newton;
  pde.advection = continuum::pde::Advection::conservative;
  pde.closure = closure;
  pde.N = static_cast<int>(std::lround(cells_per_column * th.L));
  pde.max_steps = step_budget;
  continuum::pde::SteadyResult r;
  try {
    r = continuum::pde::solve_steady(th, pde);
  } catch (const std::exception& e) {
    throw OutsideModelDomain(fmt::format("the steady solve failed: {}", e.what()));
  }
  if (!r.run.steady) throw OutsideModelDomain("the steady solve did not reach a steady state");
  return continuum::pde::profiles(r.run.problem, r.run.y);
}

JointModelProfiles newton_model(VelocityForm form, const JointParams& p, double L, double Q,
                                const std::vector<double>& x, int cells_per_column, long step_budget) {
  continuum::TheoryParams th;
  th.L = L;
  th.Q = p.q * Q;
  th.v0 = p.v0;
  th.gamma = p.gamma;
  th.theta_rep = p.theta_rep;
  th.lambda = form == VelocityForm::constant ? 0.0 : p.lambda;
  th.rt_form = continuum::RtForm::conservative;
  // theta is the solve's own variable (slope "linear"): the steady theta(x) and R(x) do not depend on how h
  // relates to theta (the exchange and the flux see theta alone), but with tan(theta) = dh/dx there is no
  // steady state where theta_rep - v/(gamma x) < -pi/2 (the wall zone x < c/(theta_rep + pi/2)). The
  // lattice-like h is the integral of tan(theta), below.
  th.slope = continuum::SlopeModel::linear;
  const continuum::pde::PdeProfiles prof =
      steady_profiles(th, continuum::pde::Closure::A, cells_per_column, step_budget);
  JointModelProfiles m;
  m.x = x;
  m.R = resample(prof.x, prof.R, x);
  m.theta = resample(prof.x, prof.theta, x);
  m.v = resample(prof.x, prof.v, x);
  m.J.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) m.J[i] = m.v[i] * m.R[i];
  m.h = height_of(x, m.theta);
  return m;
}

// The paper and minus forms: R from the implicit equation, theta from the pinned exchange
// gamma (theta_rep - theta) R = q Q/L, h the integral of tan theta (NaN from the first column whose angle
// is not a slope, theta <= -pi/2, downward).
JointModelProfiles rt_model(VelocityForm form, const JointParams& p, double L, double Q,
                            const std::vector<double>& x) {
  continuum::RtProblem pr;
  pr.Q = p.q * Q;
  pr.L = L;
  pr.v0 = p.v0;
  pr.lambda = p.lambda;
  pr.gamma = p.gamma;
  pr.form = form == VelocityForm::paper ? continuum::RtForm::paper : continuum::RtForm::minus;
  JointModelProfiles m;
  m.x = x;
  const std::size_t n = x.size();
  m.R.assign(n, kNaN);
  m.theta.assign(n, kNaN);
  m.v.assign(n, kNaN);
  m.J.assign(n, kNaN);
  m.h.assign(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    const continuum::Root root = continuum::solve_rt(pr, x[i]);
    if (root.status != continuum::RootStatus::ok || !(root.value > 0)) continue;
    m.R[i] = root.value;
    m.theta[i] = p.theta_rep - pr.Q / (p.gamma * L * root.value);
    m.v[i] = p.v0 + p.lambda * (m.theta[i] - p.theta_rep);
    m.J[i] = m.v[i] * m.R[i];
  }
  m.h = height_of(x, m.theta);
  return m;
}

// Closure A's steady state, exactly (physics.md §2.3): the sum of the exchange is the co-moving growth
// q Q/L wherever R >= R_c, so theta = theta_dn + psi f - q Q/(gamma L), f is the paper's power law with
// r = gamma psi L/(q Q) whatever v is, J = v R = q Q x/L and R = J/v(theta). The velocity correction moves
// R alone. Where R < R_c (the crossover at the far wall, thin flow) this is not the steady state: NaN
// there. v <= 0 at a column: no steady state exists (the grains would not flow down).
JointModelProfiles closure_a_model(const JointParams& p, double L, double Q, double feed_up,
                                   const std::vector<double>& x) {
  const double Qr = p.q * Q, Q_up = Qr * feed_up, Q_dn = Qr * (1 - feed_up);
  const double psi = p.theta_up - p.theta_dn;
  const double r = continuum::closure_a_exponent(p.gamma, psi, L, Qr);
  const double R_c = continuum::pde::PdeParams{}.R_c;
  const std::size_t n = x.size();
  JointModelProfiles m;
  m.x = x;
  for (auto* v : {&m.R, &m.theta, &m.J, &m.v, &m.R_up, &m.R_dn, &m.f, &m.phi_dn}) v->assign(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    const continuum::MixtureFractions fr = continuum::mixture_fractions(x[i], L, Q_up, Q_dn, r);
    const double theta = continuum::closure_a_theta(fr.f_up, p.theta_up, p.theta_dn, Qr, p.gamma, L);
    const double v = p.v0 + p.lambda * (theta - p.theta_up);
    if (!(v > 0))
      throw OutsideModelDomain(
          fmt::format("closure A: v = {:.4g} <= 0 at x = {:.4g} (theta = {:.4g} rad): no steady "
                      "state",
                      v, x[i], theta));
    const double J = Qr * x[i] / L, R = J / v;
    if (R < R_c) continue;
    m.theta[i] = theta;
    m.v[i] = v;
    m.R[i] = R;
    m.J[i] = J;
    m.f[i] = fr.f_up;
    m.R_up[i] = R * fr.f_up;
    m.R_dn[i] = R * fr.f_dn;
    m.phi_dn[i] = fr.phi_dn;
  }
  m.h = height_of(x, m.theta);
  return m;
}

}  // namespace

std::string_view to_string(MixtureClosure c) { return c == MixtureClosure::A ? "closure A" : "closure B"; }

std::optional<MixtureClosure> mixture_closure_from_string(std::string_view s) {
  if (s == "A") return MixtureClosure::A;
  if (s == "B") return MixtureClosure::B;
  return std::nullopt;
}

std::optional<VelocityForm> velocity_form_from_string(std::string_view s) {
  for (VelocityForm f :
       {VelocityForm::constant, VelocityForm::conservative, VelocityForm::paper, VelocityForm::minus})
    if (s == to_string(f)) return f;
  return std::nullopt;
}

JointModelProfiles joint_mixture_model(MixtureClosure closure, const JointParams& p, double L, double Q,
                                       double feed_up, const std::vector<double>& x, int cells_per_column,
                                       long step_budget) {
  for (double v : {p.theta_up, p.theta_dn, p.gamma, p.v0, p.q, p.lambda})
    if (!std::isfinite(v)) throw OutsideModelDomain("a parameter is not finite");
  if (!(p.gamma > 0 && p.v0 > 0 && p.q > 0))
    throw OutsideModelDomain(
        fmt::format("gamma = {:.4g}, v0 = {:.4g} and q = {:.4g} must be positive", p.gamma, p.v0, p.q));
  if (!(p.theta_up > p.theta_dn && p.theta_dn > 0))
    throw OutsideModelDomain(
        fmt::format("theta_up = {:.4g} > theta_dn = {:.4g} > 0 rad does not hold", p.theta_up, p.theta_dn));
  if (closure == MixtureClosure::A) return closure_a_model(p, L, Q, feed_up, x);
  if (!(p.theta_up < kHalfPi))
    throw OutsideModelDomain(fmt::format("theta_up = {:.4g} rad is not a slope angle", p.theta_up));
  continuum::TheoryParams th;
  th.L = L;
  th.Q = p.q * Q;
  th.v0 = p.v0;
  th.gamma = p.gamma;
  th.theta_rep = p.theta_up;  // the velocity's reference angle: v = v0 + lambda (theta - theta_up)
  th.lambda = p.lambda;
  th.slope = continuum::SlopeModel::linear;  // theta is the solve's own variable, as for one species
  th.mixture = continuum::MixtureParams{th.Q * feed_up, th.Q * (1 - feed_up), p.theta_up, p.theta_dn, {}};
  const continuum::pde::PdeProfiles prof =
      steady_profiles(th, continuum::pde::Closure::B, cells_per_column, step_budget);
  JointModelProfiles m;
  m.x = x;
  m.R_up = resample(prof.x, prof.R_up, x);
  m.R_dn = resample(prof.x, prof.R_dn, x);
  m.theta = resample(prof.x, prof.theta, x);
  m.v = resample(prof.x, prof.v, x);
  m.phi_dn = resample(prof.x, prof.phi_dn, x);
  const std::size_t n = x.size();
  m.R.resize(n);
  m.f.resize(n);
  m.J.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    m.R[i] = m.R_up[i] + m.R_dn[i];
    m.f[i] = m.R[i] > 0 ? m.R_up[i] / m.R[i] : kNaN;
    m.J[i] = m.v[i] * m.R[i];
  }
  m.h = height_of(x, m.theta);
  return m;
}

std::string_view to_string(VelocityForm f) {
  switch (f) {
    case VelocityForm::constant:
      return "constant";
    case VelocityForm::conservative:
      return "conservative";
    case VelocityForm::paper:
      return "paper";
    case VelocityForm::minus:
      return "minus";
  }
  return "?";
}

JointModelProfiles joint_model(VelocityForm form, const JointParams& p, double L, double Q,
                               const std::vector<double>& x, int cells_per_column, long step_budget) {
  for (double v : {p.theta_rep, p.gamma, p.v0, p.lambda, p.q})
    if (!std::isfinite(v)) throw OutsideModelDomain("a parameter is not finite");
  if (!(p.gamma > 0 && p.v0 > 0 && p.q > 0))
    throw OutsideModelDomain(
        fmt::format("gamma = {:.4g}, v0 = {:.4g} and q = {:.4g} must be positive", p.gamma, p.v0, p.q));
  if (!(p.theta_rep > 0 && p.theta_rep < kHalfPi))
    throw OutsideModelDomain(fmt::format("theta_rep = {:.4g} rad is not a slope angle", p.theta_rep));
  if (form == VelocityForm::paper || form == VelocityForm::minus) return rt_model(form, p, L, Q, x);
  return newton_model(form, p, L, Q, x, cells_per_column, step_budget);
}

}  // namespace silofill::compare
