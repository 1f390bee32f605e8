#include "study_joint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "r_definitions.hpp"

namespace silofill::compare {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool usable(double y, double s) { return std::isfinite(y) && std::isfinite(s) && s > 0; }

// y = b x through the origin, weighted, on [lo, hi].
Measurement proportional_slope(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& s, double lo, double hi) {
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size() && i < y.size() && i < s.size(); ++i)
    if (x[i] >= lo && x[i] <= hi && usable(y[i], s[i])) {
      const double w = 1 / (s[i] * s[i]);
      sxx += w * x[i] * x[i];
      sxy += w * x[i] * y[i];
    }
  if (!(sxx > 0)) return {kNaN, kNaN};
  return {sxy / sxx, 1 / std::sqrt(sxx)};
}

Measurement weighted_mean(const std::vector<double>& y, const std::vector<double>& s) {
  double sw = 0, swy = 0;
  for (std::size_t i = 0; i < y.size(); ++i)
    if (usable(y[i], s[i])) {
      sw += 1 / (s[i] * s[i]);
      swy += y[i] / (s[i] * s[i]);
    }
  if (!(sw > 0)) return {kNaN, kNaN};
  return {swy / sw, 1 / std::sqrt(sw)};
}

// a = lambda v0/gamma from the joint fit, its error from the fit's covariance (first-order propagation).
Measurement a_from_joint(const JointFormFit& f) {
  const int il = f.fit.index_of("lambda"), iv = f.fit.index_of("v0"), ig = f.fit.index_of("gamma");
  const double l = f.best.lambda, v = f.best.v0, g = f.best.gamma;
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(f.fit.parameters.size());
  grad(il) = v / g;
  grad(iv) = l / g;
  grad(ig) = -l * v / (g * g);
  return {l * v / g, std::sqrt(grad.dot(f.covariance * grad))};
}

// The joint fit's gamma as the exchange law sees it: the law takes the uptake as the nominal Q/L, the fit's
// rolling layer takes up q Q_fed/L, so the law's rate is gamma Q/(q Q_fed).
Measurement gamma_per_share(const JointFormFit& f, double Q, double Q_fed) {
  const int ig = f.fit.index_of("gamma"), iq = f.fit.index_of("q");
  const double g = f.best.gamma, q = f.best.q, k = Q / Q_fed;
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(f.fit.parameters.size());
  grad(ig) = k / q;
  grad(iq) = -k * g / (q * q);
  return {k * g / q, std::sqrt(grad.dot(f.covariance * grad))};
}

// r from the deposit: Eq. 7, Phi_dn = (1 - r f)(1 - f), is linear in r given the measured f = R_up/R per
// column: weighted least squares of (1 - f) - Phi_dn = r f (1 - f) over the r range (Phi's errors).
Measurement r_from_phi(const MixtureStudy& m) {
  const MixtureProfile& p = m.profile;
  double sxx = 0, sxy = 0;
  for (int i = m.exponent.range.first; i >= 0 && i <= m.exponent.range.last; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (k >= p.phi_up.size() || !usable(p.phi_up[k], p.phi_up_err[k]) || !(p.R[k] > 0)) continue;
    const double f = p.R_up[k] / p.R[k], X = f * (1 - f), y = (1 - f) - (1 - p.phi_up[k]);
    const double w = 1 / (p.phi_up_err[k] * p.phi_up_err[k]);
    sxx += w * X * X;
    sxy += w * X * y;
  }
  if (!(sxx > 0)) return {kNaN, kNaN};
  return {sxy / sxx, 1 / std::sqrt(sxx)};
}

// Closure A's gamma from r: r = gamma psi L/(q Q_fed), with psi of the joint fit (its error ignored).
Measurement gamma_from_r(const Study& st, const JointFormFit& a) {
  const double psi = a.best.theta_up - a.best.theta_dn, Qr = a.best.q * st.joint.Q;
  if (!(st.mix.ok && psi > 0)) return {kNaN, kNaN};
  return {st.mix.exponent.r.value * Qr / (psi * st.L), st.mix.exponent.r.error * Qr / (psi * st.L)};
}

void mixture_rows(const Study& st, std::vector<ConsistencyRow>& rows) {
  const Measurement none{kNaN, kNaN};
  rows.push_back(consistency_row(
      "r: ln(R_up/R_dn) = a + r ln(x/L) against Eq. 7 fitted to Φ_dn (the r range)", "r (R_up/R_dn)",
      st.mix.ok ? st.mix.exponent.r : none, "r (Φ_dn, Eq. 7)", st.mix.ok ? r_from_phi(st.mix) : none));
  const JointFormFit* a = nullptr;
  for (const JointFormFit& f : st.joint.forms)
    if (f.ok && f.fit.ok() && f.mixture && f.closure == MixtureClosure::A) a = &f;
  rows.push_back(consistency_row("closure A: r = γ ψ L/(q Q) against the joint fit's γ",
                                 "γ from r (ψ, q of the fit)", a ? gamma_from_r(st, *a) : none,
                                 "γ (joint fit, closure A)", a ? a->parameter("gamma") : none));
}

}  // namespace

JointFitData joint_data(const lattice::EnsembleProfiles& e, const MemberColumns& theta_m,
                        const MemberColumns& R_m, const MemberColumns& J_m, double L, double Q) {
  JointFitData d;
  d.L = L;
  d.Q = Q;
  d.x = e.x;
  d.R = e.R;
  d.R_err = e.R_err;
  d.theta = e.theta;
  d.theta_err = e.theta_err;
  d.J = e.J;
  d.J_err = e.J_err;
  d.R_members = R_m;
  d.theta_members = theta_m;
  d.J_members = J_m;
  return d;
}

double fed_rate(const lattice::EnsembleProfiles& e, double Q) {
  double injected = 0, steps = 0;
  for (const lattice::MemberProfiles& m : e.members) {
    injected += static_cast<double>(m.window_counters.injected);
    steps += static_cast<double>(m.window_steps);
  }
  return steps > 0 && injected > 0 ? injected / steps : Q;
}

void add_mixture_data(JointFitData& d, const lattice::EnsembleProfiles& e, const MemberColumns& R_up_m,
                      double feed_up) {
  const std::size_t n = e.x.size(), nm = R_up_m.size();
  d.feed_up = feed_up;
  d.f.assign(n, kNaN);
  d.f_err.assign(n, kNaN);
  d.f_members.assign(nm, std::vector<double>(n, kNaN));
  for (std::size_t b = 0; b < n; ++b) {
    const double U = e.species.R_up[b], R = e.R[b];
    if (!(R > 0) || nm < 2) continue;
    const double f = U / R;
    d.f[b] = f;
    double ss = 0;
    for (std::size_t m = 0; m < nm; ++m) {
      // f + df: df = (dU R - U dR)/R^2 with the member's deviations from the means
      const double lin = f + ((R_up_m[m][b] - U) * R - U * (d.R_members[m][b] - R)) / (R * R);
      d.f_members[m][b] = lin;
      ss += (lin - f) * (lin - f);
    }
    d.f_err[b] = std::sqrt(ss / static_cast<double>(nm - 1) / static_cast<double>(nm));
  }
  d.phi_dn = e.species.phi_dn;
  d.phi_dn_err = e.species.phi_dn_err;
  d.phi_dn_members.assign(nm, std::vector<double>(n, kNaN));
  for (std::size_t m = 0; m < nm; ++m)
    for (std::size_t b = 0; b < n; ++b) {
      const lattice::MemberProfiles& mp = e.members[m];
      if (b < mp.deposited.size() && mp.deposited[b] > 0)
        d.phi_dn_members[m][b] =
            1.0 - static_cast<double>(mp.deposited_up[b]) / static_cast<double>(mp.deposited[b]);
    }
}

JointParams joint_mixture_start(const Study& st, const continuum::TheoryParams& theory) {
  JointParams p;
  p.theta_up = theory.mixture->theta_up;
  p.theta_dn = theory.mixture->theta_dn;
  p.q = std::isfinite(st.mass.flux_share.value) && st.mass.flux_share.value > 0 ? st.mass.flux_share.value
                                                                                : 1.0;
  const double psi = p.theta_up - p.theta_dn;
  if (st.one.gamma.value > 0)
    p.gamma = st.one.gamma.value;
  else if (st.mix.ok && psi > 0 && st.mix.exponent.r.value > 0)
    p.gamma = st.mix.exponent.r.value * p.q * st.mass.Q_fed / (psi * theory.L);
  else
    p.gamma = 0.02;
  const OneSpeciesStudy& o = st.one;
  p.v0 = o.velocity.fit.points > 0 && o.velocity.v0.value > 0 ? o.velocity.v0.value
         : st.mass.v_kinematic.value > 0                      ? st.mass.v_kinematic.value
                                                              : 0.3;
  // lambda = ell gamma from the conservative R_t form of the total R (R = Q (x + ell)/(v0 L)), else 0.
  p.lambda = 0.0;
  for (const RtFormFit& r : o.rt)
    if (r.form == continuum::RtForm::conservative && r.status == RtFitStatus::ok && r.ell.value > 0)
      p.lambda = r.ell.value * p.gamma;
  return p;
}

// Closure A's start from its own steady state (joint_fit.hpp): theta = theta_dn - Delta + psi f with
// Delta = q Q/(gamma L) and r = psi/Delta, so the lattice's theta against its f on the window (a weighted
// straight line theta = a + psi f) and the exponent r of its f give psi, Delta, the angles and gamma; v0 is
// the speed the mass balance asks for (R = q Q x/(L v0)), lambda starts at 0. Without a usable line or r,
// the closures' common start.
JointParams closure_a_start(const Study& st, const JointFitData& d, double x_lo, double x_hi, JointParams p) {
  double sw = 0, sf = 0, st_ = 0, sff = 0, sft = 0;
  for (std::size_t b = 0; b < d.x.size(); ++b) {
    if (d.x[b] < x_lo || d.x[b] > x_hi) continue;
    if (!(std::isfinite(d.f[b]) && std::isfinite(d.theta[b]) && d.theta_err[b] > 0)) continue;
    const double w = 1 / (d.theta_err[b] * d.theta_err[b]);
    sw += w;
    sf += w * d.f[b];
    st_ += w * d.theta[b];
    sff += w * d.f[b] * d.f[b];
    sft += w * d.f[b] * d.theta[b];
  }
  const double det = sw * sff - sf * sf;
  const double r = st.mix.ok ? st.mix.exponent.r.value : kNaN;
  if (!(det > 0) || !(r > 0)) return p;
  const double psi = (sw * sft - sf * st_) / det, a = (st_ - psi * sf) / sw;
  if (!(psi > 0)) return p;
  const double delta = psi / r;
  p.theta_dn = a + delta;
  p.theta_up = p.theta_dn + psi;
  p.gamma = p.q * d.Q / (delta * d.L);
  if (st.mass.v_mass.value > 0) p.v0 = p.q * st.mass.v_mass.value;
  p.lambda = 0.0;
  return p;
}

MassBalance mass_balance(const lattice::EnsembleProfiles& e, double L, double Q, double lo, double hi) {
  MassBalance m;
  m.Q_nominal = Q;
  m.Q_fed = fed_rate(e, Q);
  const double u = m.Q_fed / L;
  const Measurement b = proportional_slope(e.x, e.J, e.J_err, lo, hi);
  m.flux_share = {b.value / u, b.error / u};
  const bool fliers = !e.JF.empty() && std::any_of(e.JF.begin(), e.JF.end(), [](double v) { return v != 0; });
  const Measurement bf = fliers ? proportional_slope(e.x, e.JF, e.JF_err, lo, hi) : Measurement{kNaN, kNaN};
  m.flier_share = {bf.value / u, bf.error / u};
  std::vector<double> v, v_err, vm, vm_err, ms, ms_err, vv, vv_err, va, va_err;
  for (std::size_t i = 0; i < e.x.size(); ++i) {
    if (e.x[i] < lo || e.x[i] > hi || !(e.R[i] > 0)) continue;
    v.push_back(e.v[i]);
    v_err.push_back(e.v_err[i]);
    vm.push_back(u * e.x[i] / e.R[i]);
    vm_err.push_back(u * e.x[i] * e.R_err[i] / (e.R[i] * e.R[i]));
    if (i >= e.R_moving.size() || !(e.R_moving[i] > 0)) continue;
    const double Rm = e.R_moving[i], sRm = e.R_moving_err[i];
    ms.push_back(Rm / e.R[i]);
    ms_err.push_back(std::hypot(sRm / e.R[i], Rm * e.R_err[i] / (e.R[i] * e.R[i])));
    vv.push_back(e.J[i] / Rm);
    vv_err.push_back(std::hypot(e.J_err[i] / Rm, e.J[i] * sRm / (Rm * Rm)));
    const double c = std::cos(e.theta[i]);
    va.push_back(vv.back() / c);
    va_err.push_back(vv_err.back() / c);
  }
  m.v_kinematic = weighted_mean(v, v_err);
  m.v_mass = weighted_mean(vm, vm_err);
  m.moving_share = weighted_mean(ms, ms_err);
  m.v_moving = weighted_mean(vv, vv_err);
  m.v_moving_along = weighted_mean(va, va_err);
  m.definitions = r_definitions(e, lo, hi);
  return m;
}

JointParams joint_start(const OneSpeciesStudy& o, const MassBalance& mass) {
  JointParams p;
  p.q = std::isfinite(mass.flux_share.value) && mass.flux_share.value > 0 ? mass.flux_share.value : 1.0;
  if (o.law.fit) {
    p.theta_rep = o.law.fit->theta_rep.value;
    p.gamma = o.law.fit->gamma.value * p.q;  // the law's uptake is Q/L, the rolling layer's q Q/L
  } else {
    p.theta_rep = o.outer.fit.points > 0 ? o.outer.theta_rep.value : 0.9;
    p.gamma = o.gamma.value > 0 ? o.gamma.value : 0.05;
  }
  p.v0 = o.velocity.fit.points > 0 && o.velocity.v0.value > 0 ? o.velocity.v0.value
         : mass.v_kinematic.value > 0                         ? mass.v_kinematic.value
                                                              : 0.5;
  p.lambda = 0.1 * p.v0;
  const ModelTable& t = o.velocity_forms;
  if (t.best >= 0) {
    const RtFormFit& r = o.rt[static_cast<std::size_t>(t.best)];
    if (r.status == RtFitStatus::ok && std::isfinite(r.ell.value) && r.ell.value > 0)
      p.lambda = r.ell.value * p.gamma;
  }
  return p;
}

// v0 - a/x fitted to the joint fit's own v(x) the way the lattice's v(x) is fitted (same window, the
// lattice's errors as weights): the like-with-like counterpart of the lattice's v0 and a, where the
// continuum's exact v(x) (v0 x/(x + lambda/gamma) for the conservative form) is not 1/x in the window.
std::optional<VelocityFit> model_velocity_fit(const Study& st, const lattice::EnsembleProfiles& e) {
  const JointFormFit* b = st.joint.best_fit();
  if (!b || b->model.v.size() != e.x.size() || st.one.velocity.fit.points == 0) return std::nullopt;
  try {
    return fit_velocity(e.x, b->model.v, e.v_err, st.one.velocity.x_lo, st.one.velocity.x_hi);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::vector<ConsistencyRow> consistency_rows(const Study& st, const lattice::EnsembleProfiles& e) {
  std::vector<ConsistencyRow> rows;
  const OneSpeciesStudy& o = st.one;
  const JointFormFit* best = st.joint.best_fit();
  const Measurement none{kNaN, kNaN};
  const Measurement g_joint = best ? best->parameter("gamma") : none;
  rows.push_back(consistency_row("γ: θ(x) = θ_rep − v/(γ x) on the outer region against the joint fit",
                                 "γ = v/c (outer θ fit)", o.gamma, "γ (joint fit)", g_joint));
  if (o.law.fit)
    rows.push_back(consistency_row("γ: the exchange law θ = θ_rep − (Q/L)/(γ R) against the joint fit",
                                   "γ (exchange law, uptake Q/L)", o.law.fit->gamma,
                                   "γ Q/(q Q_fed) (joint fit, uptake q Q_fed/L)",
                                   best ? gamma_per_share(*best, st.mass.Q_nominal, st.mass.Q_fed) : none));
  const JointFormFit* with_lambda = nullptr;
  for (const JointFormFit& f : st.joint.forms)
    if (f.ok && f.fit.ok() && f.form == VelocityForm::conservative) with_lambda = &f;
  if (best && best->form != VelocityForm::constant) with_lambda = best;
  rows.push_back(
      consistency_row("a of v(x) = v0 − a/x against λ c = λ v0/γ (the velocity correction's own consistency)",
                      "a (v(x) fit)", o.velocity.fit.points > 0 ? o.velocity.a : none,
                      with_lambda ? fmt::format("λ v0/γ ({} form)", to_string(with_lambda->form)) : "λ v0/γ",
                      with_lambda ? a_from_joint(*with_lambda) : none));
  rows.push_back(consistency_row("v0: v(x) = J/R = v0 − a/x against the joint fit", "v0 (J/R fit)",
                                 o.velocity.fit.points > 0 ? o.velocity.v0 : none, "v0 (joint fit)",
                                 best ? best->parameter("v0") : none));
  const std::optional<VelocityFit> mv = model_velocity_fit(st, e);
  const Measurement model_a = mv ? Measurement{mv->a.value, 0.0} : none;
  const Measurement model_v0 = mv ? Measurement{mv->v0.value, 0.0} : none;
  rows.push_back(consistency_row(
      "a: v0 − a/x fitted to the lattice's v(x) and to the jointly fitted continuum's, same window and "
      "weights "
      "(like with like; the pull is against the lattice's error alone)",
      "a (lattice)", o.velocity.fit.points > 0 ? o.velocity.a : none, "a (continuum)", model_a));
  rows.push_back(consistency_row("v0: the same fit, lattice against continuum", "v0 (lattice)",
                                 o.velocity.fit.points > 0 ? o.velocity.v0 : none, "v0 (continuum)",
                                 model_v0));
  rows.push_back(consistency_row("the mass balance v R = Q x/L: the rolling grains' speed against it",
                                 "mean J/R", st.mass.v_kinematic, "mean Q_fed x/(L R)", st.mass.v_mass));
  if (st.mixture) mixture_rows(st, rows);
  if (std::isfinite(st.mass.flier_share.value))
    rows.push_back(consistency_row(
        "the whole flux: the rolling layer and the fliers carry the feed, J + JF = Q_fed x/L", "q + q_fliers",
        {st.mass.flux_share.value + st.mass.flier_share.value,
         std::hypot(st.mass.flux_share.error, st.mass.flier_share.error)},
        "1", {1.0, 0.0}));
  return rows;
}

void run_joint_fit(Study& st, const lattice::EnsembleProfiles& e, const MemberData& members,
                   const continuum::TheoryParams& theory, const StudyOptions& options) {
  JointFitOptions jo;
  jo.lo = options.profile_lo;
  jo.hi = options.profile_hi;
  jo.theta_stride = std::max(1, options.slope_window);
  jo.cells_per_column = options.joint_cells_per_column;
  jo.forms = options.joint_forms;
  try {
    JointFitData d = joint_data(e, *members.theta, *members.R, *members.J, theory.L, st.mass.Q_fed);
    if (!e.two_species) {
      st.joint = fit_joint(d, joint_start(st.one, st.mass), jo);
    } else {
      // One cell per column for two species: three unknowns per cell make each solve dearer, and the faces
      // (integer x) are then half a column from the lattice's centres, where linear interpolation is exact
      // for R = b x and second order for theta and f.
      jo.cells_per_column = std::max(1, options.joint_cells_per_column / 2);
      add_mixture_data(d, e, *members.R_up, theory.mixture->Q_up / theory.Q);
      const JointParams common = joint_mixture_start(st, theory);
      std::vector<std::pair<MixtureClosure, JointParams>> starts;
      for (MixtureClosure c : options.joint_closures)
        starts.emplace_back(
            c, c == MixtureClosure::A ? closure_a_start(st, d, jo.lo * d.L, jo.hi * d.L, common) : common);
      st.joint = fit_joint_mixture(d, starts, jo);
    }
    for (auto* m : {&d.R_members, &d.theta_members, &d.J_members, &d.f_members, &d.phi_dn_members})
      m->clear();
    st.joint_data = std::move(d);
    if (st.joint.best < 0) st.joint_note = "no model of the joint fit converged";
  } catch (const std::exception& ex) {
    st.joint_note = ex.what();
  }
}

ContinuumOverlay overlay_from_joint(const JointFit& fit, const continuum::TheoryParams& theory) {
  ContinuumOverlay ov;
  ov.theory = theory;
  const JointFormFit* f = fit.best_fit();
  if (!f) {
    ov.note = "no form of the joint fit converged";
    return ov;
  }
  const JointParams& p = f->best;
  // What both species counts share: the fitted parameters, the tangent slope, the model at the columns.
  ov.theory.gamma = p.gamma;
  ov.theory.v0 = p.v0;
  ov.theory.lambda = p.lambda;
  ov.theory.Q = p.q * fit.Q;
  ov.theory.slope = continuum::SlopeModel::tangent;
  ov.profiles.located = "the lattice's column centres";
  ov.profiles.x = f->model.x;
  ov.profiles.R = f->model.R;
  ov.profiles.theta = f->model.theta;
  ov.profiles.v = f->model.v;
  ov.profiles.h = f->model.h;
  ov.ok = ov.steady = true;
  ov.seconds = fit.seconds;
  if (f->mixture) {
    ov.theory.theta_rep = p.theta_up;  // the velocity's reference angle
    ov.theory.mixture = continuum::MixtureParams{
        ov.theory.Q * fit.feed_up, ov.theory.Q * (1 - fit.feed_up), p.theta_up, p.theta_dn, {}};
    ov.profiles.R_up = f->model.R_up;
    ov.profiles.R_dn = f->model.R_dn;
    ov.profiles.phi_dn = f->model.phi_dn;
    for (double v : f->model.phi_dn) ov.profiles.phi_up.push_back(1 - v);
    ov.note = fmt::format(
        "the continuum fitted to R, θ, J, f = R_up/R and Φ_dn together (joint fit, AIC-best: {}, χ²/dof = "
        "{:.3g}): θ_up = {:.4g} rad, θ_dn = {:.4g} rad, γ = {:.4g}, v0 = {:.4g}, λ = {:.4g}, fed with q "
        "Q_fed = "
        "{:.4g} x {:.4g}; θ = arctan(dh/dx)",
        f->name, f->fit.chi2_per_dof(), p.theta_up, p.theta_dn, p.gamma, p.v0, p.lambda, p.q, fit.Q);
    return ov;
  }
  ov.theory.theta_rep = p.theta_rep;
  ov.theory.rt_form = f->form == VelocityForm::paper   ? continuum::RtForm::paper
                      : f->form == VelocityForm::minus ? continuum::RtForm::minus
                                                       : continuum::RtForm::conservative;
  ov.note = fmt::format(
      "the continuum fitted to R, θ and J together (joint fit, AIC-best form: {}, χ²/dof = {:.3g}): θ_rep = "
      "{:.4g} rad, γ = {:.4g}, v0 = {:.4g}, λ = {:.4g}, fed with q Q_fed = {:.4g} x {:.4g}; θ = "
      "arctan(dh/dx)",
      to_string(f->form), f->fit.chi2_per_dof(), p.theta_rep, p.gamma, p.v0, p.lambda, p.q, fit.Q);
  return ov;
}

}  // namespace silofill::compare
