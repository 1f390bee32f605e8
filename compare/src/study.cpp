#include "silofill/compare/study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "silofill/continuum/pde/steady.hpp"
#include "study_joint.hpp"

namespace silofill::compare {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Columns = std::vector<std::vector<double>>;  // [member][column]

struct Points {
  std::vector<double> x, y, s;
};

// The points of a profile in [lo, hi] with a finite value and a positive, finite standard error.
Points window(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& s,
              double lo, double hi) {
  Points p;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] >= lo && x[i] <= hi && std::isfinite(y[i]) && std::isfinite(s[i]) && s[i] > 0) {
      p.x.push_back(x[i]);
      p.y.push_back(y[i]);
      p.s.push_back(s[i]);
    }
  return p;
}

Measurement weighted_mean(const Points& p) {
  double sw = 0, swy = 0;
  for (std::size_t i = 0; i < p.y.size(); ++i) {
    sw += 1 / (p.s[i] * p.s[i]);
    swy += p.y[i] / (p.s[i] * p.s[i]);
  }
  if (sw == 0) throw std::invalid_argument("no point with a positive error in the outer region");
  return {swy / sw, 1 / std::sqrt(sw)};
}

// The profiles the fits see: ensemble means (or the means of one bootstrap resample) with the full
// ensemble's standard errors.
struct Inputs {
  std::vector<double> theta, R, v, R_up, R_dn, J;
};

struct Errors {
  const std::vector<double>*theta, *R, *v, *R_up, *R_dn, *J;
};

struct Setup {
  const std::vector<double>* x;
  Errors err;
  double outer_lo, outer_hi, lo, hi, Q, L;
  double r_window_lo, r_window_hi;  // the fixed r window, lattice units
  int slope_window;
  bool mixture;
  double Q_up, Q_dn;
  std::vector<int> mix_columns;   // columns usable in the mixture profile
  std::vector<double> cov_up_dn;  // per mixture column
  // The bootstrap's resamples keep the full ensemble's windows (null / -1: the criteria choose).
  const OuterRegion* fixed_outer = nullptr;
  int fixed_r_first = -1, fixed_r_last = -1;
  const std::vector<double>*phi_up, *phi_up_err;
};

OneSpeciesStudy one_species(const Setup& s, const Inputs& in) {
  OneSpeciesStudy o;
  o.x_lo = s.lo;
  o.x_hi = s.hi;
  o.outer_lo = s.outer_lo;
  o.outer_hi = s.outer_hi;
  const Points R = window(*s.x, in.R, *s.err.R, s.lo, s.hi);
  const Points v = window(*s.x, in.v, *s.err.v, s.lo, s.hi);
  const Points th_search = window(*s.x, in.theta, *s.err.theta, s.outer_lo, s.outer_hi);
  bool all = true;
  auto attempt = [&](const char* what, auto&& f) {
    try {
      f();
      return true;
    } catch (const std::exception& e) {
      o.notes.push_back(fmt::format("{}: {}", what, e.what()));
      all = false;
      return false;
    }
  };
  const double inf = std::numeric_limits<double>::infinity();
  attempt("linearity of R(x)", [&] { o.linearity = fit_linearity(R.x, R.y, R.s, -inf, inf); });
  const bool outer_ok = attempt("outer angle", [&] {
    OuterRegionCriterion criterion;
    criterion.stride = std::max(1, s.slope_window);
    o.region = s.fixed_outer
                   ? *s.fixed_outer
                   : outer_region(th_search.x, th_search.y, th_search.s, s.outer_lo, s.outer_hi, criterion);
    o.outer_lo = o.region.x_lo;
    o.outer_hi = o.region.x_hi;
    const Points th = window(*s.x, in.theta, *s.err.theta, o.outer_lo, o.outer_hi);
    const Points v_out = window(*s.x, in.v, *s.err.v, o.outer_lo, o.outer_hi);
    o.outer = fit_outer_angle(th.x, th.y, th.s, -inf, inf);
    o.outer.x_lo = o.outer_lo;
    o.outer.x_hi = o.outer_hi;
    o.v_outer = weighted_mean(v_out);
    o.gamma = gamma_from_outer_fit(o.outer, o.v_outer);
    if (!(o.gamma.value > 0))
      throw std::invalid_argument(fmt::format("gamma = {} is not positive", o.gamma.value));
  });
  const bool velocity_ok = attempt("velocity v(x) = v0 - a/x", [&] {
    o.velocity = fit_velocity(v.x, v.y, v.s, -inf, inf);
    o.velocity.x_lo = s.lo;
    o.velocity.x_hi = s.hi;
  });
  if (outer_ok && velocity_ok)
    attempt("lambda from v(x)", [&] { o.lambda_velocity = lambda_from_velocity(o.velocity, o.gamma); });
  if (outer_ok)
    attempt("R_t forms", [&] {
      RtFitSetup setup;
      setup.Q = s.Q;
      setup.L = s.L;
      setup.gamma = o.gamma;
      o.rt = fit_rt_forms(R.x, R.y, R.s, setup);
      o.velocity_forms = velocity_form_table(o.rt);
    });
  else
    all = false;
  o.ok = all;
  return o;
}

MixtureProfile mixture_profile(const Setup& s, const Inputs& in, const lattice::EnsembleProfiles& e) {
  MixtureProfile p;
  p.L = s.L;
  p.Q_up = s.Q_up;
  p.Q_dn = s.Q_dn;
  for (std::size_t k = 0; k < s.mix_columns.size(); ++k) {
    const auto b = static_cast<std::size_t>(s.mix_columns[k]);
    p.x.push_back((*s.x)[b]);
    p.R_up.push_back(in.R_up[b]);
    p.R_dn.push_back(in.R_dn[b]);
    p.R.push_back(in.R_up[b] + in.R_dn[b]);
    p.R_up_err.push_back((*s.err.R_up)[b]);
    p.R_dn_err.push_back((*s.err.R_dn)[b]);
    p.cov_up_dn.push_back(s.cov_up_dn[k]);
    p.phi_up.push_back((*s.phi_up)[b]);
    p.phi_up_err.push_back((*s.phi_up_err)[b]);
  }
  (void)e;
  return p;
}

// r over the fixed window: the first and last mixture columns inside it whose rolling layer holds both
// species (the range criterion's resolution cut is not applied: the window is the test).
void fixed_window_exponent(const Setup& s, MixtureStudy& m) {
  int first = -1, last = -1;
  for (std::size_t i = 0; i < m.profile.x.size(); ++i) {
    const double x = m.profile.x[i];
    if (x < s.r_window_lo || x > s.r_window_hi || !(m.profile.R_up[i] > 0.0 && m.profile.R_dn[i] > 0.0))
      continue;
    if (first < 0) first = static_cast<int>(i);
    last = static_cast<int>(i);
  }
  if (first < 0 || last < first + 2) {
    m.notes.push_back(
        fmt::format("fixed-window r: fewer than 3 columns with both species in [{:.1f}, {:.1f}]",
                    s.r_window_lo, s.r_window_hi));
    return;
  }
  ExponentOptions eo;
  eo.fixed_first = first;
  eo.fixed_last = last;
  try {
    m.fixed_window = fit_mixture_exponent(m.profile, eo);
    m.fixed_window_ok = m.fixed_window.range.found && std::isfinite(m.fixed_window.r.value);
  } catch (const std::exception& ex) {
    m.notes.push_back(fmt::format("fixed-window r: {}", ex.what()));
  }
}

MixtureStudy mixture_part(const Setup& s, const Inputs& in, const lattice::EnsembleProfiles& e, bool full) {
  MixtureStudy m;
  try {
    m.profile = mixture_profile(s, in, e);
    m.columns = s.mix_columns;
    ExponentOptions eo;
    eo.fixed_first = s.fixed_r_first;
    eo.fixed_last = s.fixed_r_last;
    m.exponent = fit_mixture_exponent(m.profile, eo);
    m.ok = m.exponent.range.found;
    if (!m.ok) m.notes.push_back("mixture exponent: no range: " + m.exponent.range.reason);
  } catch (const std::exception& ex) {
    m.notes.push_back(fmt::format("mixture exponent: {}", ex.what()));
    return m;
  }
  if (full) fixed_window_exponent(s, m);
  LocalExponent first_pass;
  try {
    first_pass = logit_profile(m.profile, RangeCriterion{});
    ConstancyOptions co;
    co.lo = s.lo / s.L;
    co.hi = s.hi / s.L;
    m.constancy = exponent_constancy(first_pass, s.L, co);
    if (!m.constancy.ok())
      m.notes.push_back(fmt::format("r(x) constancy: {} of {} segments have an exponent", m.constancy.used,
                                    m.constancy.segments.size()));
  } catch (const std::exception& ex) {
    m.notes.push_back(fmt::format("r(x) constancy: {}", ex.what()));
  }
  if (!full || !m.ok) return m;
  try {
    m.phi = compare_phi(m.profile, m.exponent.r, m.exponent.logit_at_L, m.exponent.range.first,
                        m.exponent.range.last);
  } catch (const std::exception& ex) {
    m.notes.push_back(fmt::format("Phi from r: {}", ex.what()));
  }
  try {
    if (first_pass.x.size() != m.profile.x.size()) throw std::runtime_error("no logit profile");
    m.closure_range = closure_range(first_pass, s.L, RangeCriterion{});
    if (m.closure_range.found) {
      m.closures = fit_closures(first_pass, s.L, m.closure_range.first, m.closure_range.last);
      m.closure_table = closure_table(m.closures);
      m.closures_ok = true;
    } else {
      m.notes.push_back("closures: no range: " + m.closure_range.reason);
    }
  } catch (const std::exception& ex) {
    m.notes.push_back(fmt::format("closures: {}", ex.what()));
  }
  try {
    const double lo = m.exponent.range.x_lo, hi = m.exponent.range.x_hi;
    const Points J = window(*s.x, in.J, *s.err.J, lo, hi);
    const Points R = window(*s.x, in.R, *s.err.R, lo, hi);
    const double inf = std::numeric_limits<double>::infinity();
    m.flux_linearity = fit_linearity(J.x, J.y, J.s, -inf, inf);
    m.R_linearity = fit_linearity(R.x, R.y, R.s, -inf, inf);
    m.flux_ok = true;
  } catch (const std::exception& ex) {
    m.notes.push_back(fmt::format("flux check v_up R_up + v_dn R_dn ~ x: {}", ex.what()));
  }
  return m;
}

// What one bootstrap resample estimates, by name: the headline numbers (headline_names(), in that order,
// which BootstrapResult::estimates keeps), then for a mixture the exponent of each constancy segment
// ("r_segment_0", ...) and their relative spread ("r_relative_spread").
struct NamedEstimates {
  std::vector<std::string> names;
  std::vector<double> values;
  void add(std::string name, double value) {
    names.push_back(std::move(name));
    values.push_back(value);
  }
};

NamedEstimates resample_estimates(const OneSpeciesStudy& o, const MixtureStudy* m) {
  std::vector<double> h(headline_names().size(), kNaN);
  h[0] = o.outer.fit.points > 0 ? o.outer.theta_rep.value : kNaN;
  h[1] = o.gamma.value > 0 ? o.gamma.value : kNaN;
  if (o.velocity.fit.points > 0) {
    h[2] = o.velocity.v0.value;
    h[3] = o.velocity.a.value;
  }
  for (std::size_t f = 0; f < o.rt.size() && f < 3; ++f)
    if (o.rt[f].usable()) h[4 + f] = o.rt[f].lambda.value;
  if (m && m->ok) h[7] = m->exponent.r.value;
  NamedEstimates named;
  for (std::size_t k = 0; k < h.size(); ++k) named.add(headline_names()[k], h[k]);
  if (!m) return named;
  const ExponentConstancy& c = m->constancy;
  for (std::size_t k = 0; k < static_cast<std::size_t>(ConstancyOptions{}.segments); ++k)
    named.add(fmt::format("r_segment_{}", k), k < c.segments.size() ? c.segments[k].r.value : kNaN);
  named.add("r_relative_spread", c.ok() ? c.relative_spread : kNaN);
  return named;
}

// The bootstrap errors of the constancy's estimates go to the mixture study; the headline numbers' stay.
void take_constancy_errors(BootstrapResult& b, const std::vector<std::string>& names, MixtureStudy& mix) {
  std::vector<BootstrapEstimate> headline;
  for (std::size_t k = 0; k < names.size() && k < b.estimates.size(); ++k) {
    if (names[k].rfind("r_segment_", 0) == 0)
      mix.constancy_r_boot.push_back(b.estimates[k].standard_error);
    else if (names[k] == "r_relative_spread")
      mix.relative_spread_boot = b.estimates[k].standard_error;
    else
      headline.push_back(b.estimates[k]);
  }
  b.estimates = std::move(headline);
}

struct MeanError {
  double mean, error;
};

// Mean and standard error over the given members (repeats count) of the finite values of column b.
MeanError member_mean_error(const Columns& c, const std::vector<int>& members, std::size_t b) {
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int i : members) {
    const double v = c[static_cast<std::size_t>(i)][b];
    if (std::isfinite(v)) {
      sum += v;
      sum2 += v * v;
      ++n;
    }
  }
  if (n == 0) return {kNaN, kNaN};
  const double mean = sum / n;
  if (n == 1) return {mean, kNaN};
  const double var = std::max(0.0, (sum2 - n * mean * mean) / (n - 1));
  return {mean, std::sqrt(var / n)};
}

// cov(mean of a, mean of b) over the given members for column b (the per-member covariance over n).
double member_covariance(const Columns& a, const Columns& c, const std::vector<int>& members, std::size_t b) {
  const std::size_t n = members.size();
  if (n < 2) return 0.0;
  double ma = 0, mc = 0;
  for (int i : members) {
    ma += a[static_cast<std::size_t>(i)][b] / static_cast<double>(n);
    mc += c[static_cast<std::size_t>(i)][b] / static_cast<double>(n);
  }
  double cov = 0;
  for (int i : members)
    cov += (a[static_cast<std::size_t>(i)][b] - ma) * (c[static_cast<std::size_t>(i)][b] - mc);
  return cov / static_cast<double>(n * (n - 1));
}

ContinuumOverlay overlay(const Study& st, const continuum::TheoryParams& theory,
                         const continuum::pde::PdeParams& pde) {
  ContinuumOverlay ov;
  ov.theory = theory;
  std::vector<std::string> used, skipped;
  const OneSpeciesStudy& o = st.one;
  if (o.velocity.fit.points > 0 && o.velocity.v0.value > 0) {
    ov.theory.v0 = o.velocity.v0.value;
    used.push_back(fmt::format("v0 = {:.4g}", ov.theory.v0));
  }
  if (!st.mixture && o.law.fit) {
    // The thin-flow steady state obeys the exchange law exactly (gamma R (theta_rep - theta) = Q/L), so the
    // law fitted with the measured R gives the theory the lattice's own theta_rep and gamma.
    const ExchangeLawFit& f = *o.law.fit;
    ov.theory.theta_rep = f.theta_rep.value;
    ov.theory.gamma = f.gamma.value;
    used.push_back(
        fmt::format("theta_rep = {:.4g} rad and gamma = {:.4g} from the exchange law over [{:.4g}, "
                    "{:.4g}]",
                    f.theta_rep.value, f.gamma.value, f.x_lo, f.x_hi));
  } else if (!st.mixture) {
    if (!o.law.why_not.empty()) skipped.push_back("the exchange law: " + o.law.why_not);
    // gamma only where the thin-flow angle deficit v0/(gamma x) stays below theta_rep on the window.
    if (o.gamma.value > 0 && ov.theory.v0 / (o.gamma.value * st.one.x_lo) < ov.theory.theta_rep) {
      ov.theory.gamma = o.gamma.value;
      used.push_back(fmt::format("gamma = {:.4g}", ov.theory.gamma));
    } else if (o.gamma.value > 0) {
      skipped.push_back(
          fmt::format("the fitted gamma = {:.4g} makes v0/(gamma x) exceed theta_rep", o.gamma.value));
    }
    if (o.outer.fit.points > 0 && o.outer.theta_rep.value > 0 && o.outer.theta_rep.value < 1.5) {
      ov.theory.theta_rep = o.outer.theta_rep.value;
      used.push_back(fmt::format("theta_rep = {:.4g} rad", ov.theory.theta_rep));
    } else if (o.outer.fit.points > 0) {
      skipped.push_back(fmt::format("the fitted theta_rep = {:.4g} rad is not a slope angle in (0, 1.5)",
                                    o.outer.theta_rep.value));
    }
  }
  if (!st.mixture) {
    const ModelTable& t = o.velocity_forms;
    if (t.best >= 0) {
      const RtFormFit& best = o.rt[static_cast<std::size_t>(t.best)];
      ov.theory.rt_form = best.form;
      // R fixes ell = lambda/gamma; lambda goes with the gamma the theory is given (the law's, or the outer
      // region's that the fit's lambda was computed with).
      ov.theory.lambda = best.status == RtFitStatus::ok ? best.ell.value * ov.theory.gamma : 0.0;
      used.push_back(fmt::format("lambda = {:.4g} ({} form, the AIC best)", ov.theory.lambda,
                                 continuum::to_string(best.form)));
    }
  } else if (st.mix.ok && theory.mixture) {
    // Closure A: r = gamma psi L/Q sets gamma from the fitted r. Where Q/(gamma L) > theta_dn the
    // closure-A angle theta_dn + psi f - Q/(gamma L) is negative next to the far wall; the steady state
    // still exists (mixture-B: Newton converges), so gamma is used; if the solve fails the scene's gamma
    // is tried and the note says so.
    const double psi = theory.mixture->theta_up - theory.mixture->theta_dn;
    const double r = st.mix.exponent.r.value;
    const double g = psi > 0 && r > 0 ? r * theory.Q / (psi * theory.L) : 0.0;
    if (g > 0) {
      ov.theory.gamma = g;
      used.push_back(fmt::format("gamma = r Q/(psi L) = {:.4g} from r = {:.4g}", ov.theory.gamma, r));
    }
  }
  ov.theory.slope = continuum::SlopeModel::tangent;  // theta = arctan(dh/dx), as the lattice measures it
  continuum::pde::PdeParams p = pde;
  p.method = continuum::pde::Method::newton;
  p.advection = continuum::pde::Advection::conservative;
  const auto start = std::chrono::steady_clock::now();
  auto attempt = [&](const continuum::TheoryParams& th) {
    const continuum::pde::SteadyResult r = continuum::pde::solve_steady(th, p);
    ov.profiles = continuum::pde::profiles(r.run.problem, r.run.y);
    ov.steady = r.run.steady;
  };
  try {
    attempt(ov.theory);
    ov.ok = true;
  } catch (const std::exception& e) {
    if (st.mixture && ov.theory.gamma != theory.gamma) {
      ov.note = fmt::format("with gamma = {:.4g}: {}; retried with the scene's gamma = {:.4g}. ",
                            ov.theory.gamma, e.what(), theory.gamma);
      ov.theory.gamma = theory.gamma;
      used.pop_back();
      try {
        attempt(ov.theory);
        ov.ok = true;
      } catch (const std::exception& e2) {
        ov.note += e2.what();
      }
    } else if (ov.theory.lambda != 0) {
      ov.note =
          fmt::format("with lambda = {:.4g}: {}; retried with lambda = 0. ", ov.theory.lambda, e.what());
      ov.theory.lambda = 0;
      try {
        attempt(ov.theory);
        ov.ok = true;
      } catch (const std::exception& e2) {
        ov.note += e2.what();
      }
    } else {
      ov.note = e.what();
    }
  }
  ov.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ov.note = "continuum steady state (Newton) with " +
            (used.empty() ? std::string("the scene's parameters") : "") +
            [&] {
              std::string s;
              for (std::size_t i = 0; i < used.size(); ++i) s += (i ? ", " : "") + used[i];
              return s;
            }() +
            [&] {
              std::string s;
              for (const std::string& k : skipped) s += "; not used: " + k;
              return s;
            }() +
            (ov.note.empty() ? "" : "; " + ov.note);
  return ov;
}

}  // namespace

Study analyse(const lattice::EnsembleProfiles& e, const continuum::TheoryParams& theory,
              const continuum::pde::PdeParams& pde, const StudyOptions& options) {
  if (e.members.empty()) throw std::invalid_argument("analyse: the ensemble has no members");
  const std::size_t n = e.x.size();
  for (const auto* v : {&e.theta, &e.theta_err, &e.R, &e.R_err, &e.v, &e.v_err, &e.J, &e.J_err})
    if (v->size() != n) throw std::invalid_argument("analyse: profiles of mismatched length");
  Study st;
  st.mixture = e.two_species;
  st.L = theory.L;
  st.Q = theory.Q;
  st.members = static_cast<int>(e.members.size());

  // Per-member profiles for the bootstrap.
  Columns theta_m, R_m, v_m, R_up_m, R_dn_m, J_m;
  for (const lattice::MemberProfiles& m : e.members) {
    if (m.R.size() != n || m.J.size() != n || m.h.size() != n)
      throw std::invalid_argument("analyse: a member's profiles do not match the ensemble's columns");
    theta_m.push_back(lattice::windowed_angle(m.h, options.slope_window));
    R_m.push_back(m.R);
    J_m.push_back(m.J);
    std::vector<double> v(n, kNaN);
    for (std::size_t b = 0; b < n; ++b)
      if (m.R[b] > 0) v[b] = m.J[b] / m.R[b];
    v_m.push_back(std::move(v));
    if (e.two_species) {
      if (m.R_up.size() != n) throw std::invalid_argument("analyse: a member has no species profiles");
      R_up_m.push_back(m.R_up);
      std::vector<double> dn(n);
      for (std::size_t b = 0; b < n; ++b) dn[b] = m.R[b] - m.R_up[b];
      R_dn_m.push_back(std::move(dn));
    }
  }

  Setup s;
  s.x = &e.x;
  const lattice::SpeciesProfiles& sp = e.species;
  s.err = {&e.theta_err, &e.R_err, &e.v_err, &sp.R_up_err, &sp.R_dn_err, &e.J_err};
  s.outer_lo = e.x[static_cast<std::size_t>(e.outer_first)];
  s.outer_hi = e.x[static_cast<std::size_t>(std::max(e.outer_first, e.outer_last - 1))];
  s.slope_window = options.slope_window;
  s.lo = options.profile_lo * theory.L;
  s.hi = options.profile_hi * theory.L;
  s.r_window_lo = options.r_window_lo * theory.L;
  s.r_window_hi = options.r_window_hi * theory.L;
  s.Q = theory.Q;
  s.L = theory.L;
  s.mixture = e.two_species;
  s.Q_up = theory.mixture ? theory.mixture->Q_up : 0.0;
  s.Q_dn = theory.mixture ? theory.mixture->Q_dn : 0.0;
  s.phi_up = &sp.phi_up;
  s.phi_up_err = &sp.phi_up_err;
  if (e.two_species) {
    if (!theory.mixture)
      throw std::invalid_argument("analyse: a two-species ensemble needs mixture parameters");
    const std::size_t nm = e.members.size();
    for (std::size_t b = 0; b < n; ++b) {
      const double su = sp.R_up_err[b], sd = sp.R_dn_err[b];
      // The inner region next to the far wall is left out by the profile window's lower edge (the same
      // rule as for the one-species fits); the top of the pile by the range criterion's top cut.
      if (e.x[b] < s.lo) continue;
      if (!(std::isfinite(su) && su > 0 && std::isfinite(sd) && sd > 0 && e.x[b] <= theory.L)) continue;
      if (!(sp.R_up[b] >= 0 && sp.R_dn[b] >= 0)) continue;
      double mu = 0, md = 0, c = 0;
      for (std::size_t m = 0; m < nm; ++m) {
        mu += R_up_m[m][b] / static_cast<double>(nm);
        md += R_dn_m[m][b] / static_cast<double>(nm);
      }
      for (std::size_t m = 0; m < nm; ++m) c += (R_up_m[m][b] - mu) * (R_dn_m[m][b] - md);
      s.mix_columns.push_back(static_cast<int>(b));
      s.cov_up_dn.push_back(nm > 1 ? c / static_cast<double>(nm * (nm - 1)) : 0.0);
    }
  }

  Inputs full{e.theta, e.R, e.v, sp.R_up, sp.R_dn, e.J};
  st.one = one_species(s, full);
  st.one.law = pile_exchange_law(e, theory.L, theory.Q, options.slope_window);
  if (e.two_species) st.mix = mixture_part(s, full, e, true);

  if (options.bootstrap_resamples >= 2 && e.members.size() >= 2) {
    // Each resample repeats the fits with its own mean profiles and its own standard errors (the fits'
    // weights) over the full ensemble's windows (outer region, r range). Weights taken from the full
    // ensemble are correlated with its means: they made the bootstrap error of theta_rep 0.57 of the true
    // scatter on synthetic ensembles. Windows chosen again in every resample: a resample deviates from
    // the truth by sqrt(2) sigma and its errors are noisier (repeated members), so the criteria cut the
    // windows far more often than in real ensembles and the bootstrap error of r came out 4 to 17 times
    // the true scatter. Both measured by Study.FitAndBootstrapErrorsMatchTheScatterOverEnsembles. The
    // error is therefore the statistical one given the windows.
    BootstrapOptions bo;
    bo.resamples = options.bootstrap_resamples;
    bo.seed = options.bootstrap_seed;
    st.bootstrap = bootstrap(
        static_cast<int>(e.members.size()),
        [&](const std::vector<int>& members) {
          Inputs in;
          struct ResampleErrors {
            std::vector<double> theta, R, v, R_up, R_dn, J;
          } err;
          auto fill = [&](std::vector<double>& mean, std::vector<double>& se, const Columns& cols) {
            mean.resize(n);
            se.resize(n);
            for (std::size_t b = 0; b < n; ++b) {
              const MeanError me = member_mean_error(cols, members, b);
              mean[b] = me.mean;
              se[b] = me.error;
            }
          };
          fill(in.theta, err.theta, theta_m);
          fill(in.R, err.R, R_m);
          fill(in.v, err.v, v_m);
          fill(in.J, err.J, J_m);
          Setup rs = s;
          rs.fixed_outer = &st.one.region;
          if (st.mix.ok) {
            rs.fixed_r_first = st.mix.exponent.range.first;
            rs.fixed_r_last = st.mix.exponent.range.last;
          }
          if (e.two_species) {
            fill(in.R_up, err.R_up, R_up_m);
            fill(in.R_dn, err.R_dn, R_dn_m);
            for (std::size_t k = 0; k < s.mix_columns.size(); ++k)
              rs.cov_up_dn[k] =
                  member_covariance(R_up_m, R_dn_m, members, static_cast<std::size_t>(s.mix_columns[k]));
          }
          rs.err = {&err.theta, &err.R, &err.v, &err.R_up, &err.R_dn, &err.J};
          const OneSpeciesStudy o = one_species(rs, in);
          if (!e.two_species) return resample_estimates(o, nullptr).values;
          const MixtureStudy m = mixture_part(rs, in, e, false);
          return resample_estimates(o, &m).values;
        },
        bo);
    take_constancy_errors(st.bootstrap, resample_estimates(st.one, e.two_species ? &st.mix : nullptr).names,
                          st.mix);
  }
  st.mass = mass_balance(e, theory.L, theory.Q, s.lo, s.hi);
  if (options.run_continuum && options.joint_fit) {
    const MemberColumns no_species;
    run_joint_fit(st, e, {&theta_m, &R_m, &J_m, e.two_species ? &R_up_m : &no_species}, theory, options);
  }
  st.consistency = consistency_rows(st, e);
  if (options.run_continuum) {
    st.overlay = st.joint.best >= 0 ? overlay_from_joint(st.joint, theory) : overlay(st, theory, pde);
    if (st.joint.best < 0 && options.joint_fit)
      st.overlay.note = "no joint fit (" + st.joint_note + "), so the one-by-one fits instead: " + st.overlay.note;
    if (options.continuum_cost && st.overlay.ok) {
      try {
        continuum::pde::PdeParams p = pde;
        p.advection = continuum::pde::Advection::conservative;
        st.overlay.cost = continuum_cost(st.overlay.theory, p);
      } catch (const std::exception& ex) {
        st.overlay.cost.notes.push_back(std::string("the reference grid failed: ") + ex.what());
      }
    }
  }
  return st;
}

}  // namespace silofill::compare
