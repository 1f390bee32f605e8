#include "silofill/compare/mixture_exponent.hpp"

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "silofill/continuum/mixture.hpp"

namespace silofill::compare {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The variable logit f is linear in: u = ln(x/L) (closure A) or u = (x - L)/L (closure B).
double closure_variable(Closure c, double x, double L) {
  return c == Closure::A ? std::log(x / L) : (x - L) / L;
}

// Weighted straight line logit = a + slope u over the indices [first, last] with a finite logit.
FitResult line_fit(const LocalExponent& local, double L, Closure closure, int first, int last,
                   const char* slope_name) {
  std::vector<int> use;
  for (int i = first; i <= last; ++i)
    if (std::isfinite(local.logit[static_cast<std::size_t>(i)])) use.push_back(i);
  const auto n = static_cast<Eigen::Index>(use.size());
  Eigen::MatrixXd X(n, 2);
  Eigen::VectorXd y(n), s(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(use[static_cast<std::size_t>(k)]);
    X(k, 0) = 1.0;
    X(k, 1) = closure_variable(closure, local.x[i], L);
    y(k) = local.logit[i];
    s(k) = local.logit_err[i];
  }
  return fit_linear_model(X, y, s, {"a", slope_name});
}

void check_same_length(const std::vector<double>& v, std::size_t n, const char* name, bool optional) {
  if (optional && v.empty()) return;
  if (v.size() != n)
    throw std::invalid_argument(
        fmt::format("mixture profile: {} has {} entries for {} columns", name, v.size(), n));
}

}  // namespace

LocalExponent logit_profile(const MixtureProfile& p, const RangeCriterion& c,
                            const std::vector<double>& f_smooth, const std::vector<double>& R_smooth) {
  const std::size_t n = p.x.size();
  check_same_length(p.R_up, n, "R_up", false);
  check_same_length(p.R_up_err, n, "R_up_err", false);
  check_same_length(p.R_dn, n, "R_dn", false);
  check_same_length(p.R_dn_err, n, "R_dn_err", false);
  check_same_length(p.R, n, "R", false);
  check_same_length(p.cov_up_dn, n, "cov_up_dn", true);
  check_same_length(p.phi_up, n, "phi_up", true);
  check_same_length(p.phi_up_err, n, "phi_up_err", true);
  check_same_length(f_smooth, n, "f_smooth", true);
  check_same_length(R_smooth, f_smooth.empty() ? 0 : n, "R_smooth", f_smooth.empty());
  if (p.phi_up.size() != p.phi_up_err.size())
    throw std::invalid_argument("mixture profile: phi_up and phi_up_err differ in length");
  if (!(p.L > 0.0) || !(p.Q_up > 0.0) || !(p.Q_dn > 0.0) || !std::isfinite(p.L) || !std::isfinite(p.Q_up) ||
      !std::isfinite(p.Q_dn))
    throw std::invalid_argument("mixture profile: L, Q_up and Q_dn must be positive and finite");
  if (!(c.k_sigma >= 0.0) || !(c.alpha > 0.0 && c.alpha < 1.0) || c.min_points < 3 || c.top_window < 1)
    throw std::invalid_argument(
        "mixture exponent: k_sigma >= 0, 0 < alpha < 1, min_points >= 3 and top_window >= 1 required");

  LocalExponent out;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = p.x[i], up = p.R_up[i], dn = p.R_dn[i], R = p.R[i], su = p.R_up_err[i],
                 sd = p.R_dn_err[i], cov = p.cov_up_dn.empty() ? 0.0 : p.cov_up_dn[i];
    if (!std::isfinite(x) || !(x > 0.0) || x > p.L)
      throw std::invalid_argument(fmt::format("mixture profile: x[{}] = {} is not in (0, L]", i, x));
    if (i > 0 && !(x > p.x[i - 1]))
      throw std::invalid_argument(fmt::format("mixture profile: x is not increasing at index {}", i));
    for (const double v : {up, dn, R, su, sd})
      if (!std::isfinite(v) || v < 0.0)
        throw std::invalid_argument(fmt::format(
            "mixture profile: R_up, R_dn, R or an error at index {} is negative or not finite", i));
    if (!std::isfinite(cov))
      throw std::invalid_argument(fmt::format("mixture profile: cov_up_dn[{}] is not finite", i));
    if (std::abs(R - up - dn) > 1e-9 * R)
      throw std::invalid_argument(
          fmt::format("mixture profile: R[{}] = {} differs from R_up + R_dn = {}", i, R, up + dn));
    out.x.push_back(x);
    // The reference values that set the errors, the bias correction and the resolution: the data
    // themselves, or R f_smooth and R (1 - f_smooth) from a smooth fit (then neither the weights nor the
    // selection of a point depend on that point's own noise).
    double ru = up, rd = dn;
    if (!f_smooth.empty() && up > 0.0 && dn > 0.0) {  // (elsewhere the logit is undefined anyway)
      const double fs = f_smooth[i];
      if (!(fs > 0.0 && fs < 1.0))
        throw std::invalid_argument(fmt::format("logit_profile: f_smooth[{}] = {} is not in (0, 1)", i, fs));
      const double Rs = R_smooth[i];
      if (!(Rs > 0.0) || !std::isfinite(Rs))
        throw std::invalid_argument(fmt::format("logit_profile: R_smooth[{}] = {} is not positive", i, Rs));
      ru = Rs * fs;
      rd = Rs * (1.0 - fs);
    }
    double f = kNaN, f_err = kNaN, logit = kNaN, logit_err = kNaN;
    if (R > 0.0) f = up / R;
    if (up > 0.0 && dn > 0.0 && su > 0.0 && sd > 0.0) {
      const double var = su * su / (ru * ru) + sd * sd / (rd * rd) - 2.0 * cov / (ru * rd);
      if (!(var > 0.0))
        throw std::invalid_argument(
            fmt::format("mixture profile: cov_up_dn[{}] makes the variance of logit f non-positive", i));
      // Second-order (delta-method) bias correction: E[ln X] = ln mu - sigma^2/(2 mu^2) + O(sigma^4).
      logit = std::log(up / dn) + 0.5 * (su * su / (ru * ru) - sd * sd / (rd * rd));
      logit_err = std::sqrt(var);
      f_err = (ru / (ru + rd)) * (rd / (ru + rd)) * logit_err;  // f (1 - f) sigma_logit
    }
    out.f.push_back(f);
    out.f_err.push_back(f_err);
    out.logit.push_back(logit);
    out.logit_err.push_back(logit_err);
    const double Rr = ru + rd;
    const bool resolved =
        std::isfinite(logit) && ru / Rr - c.k_sigma * f_err > 0.0 && rd / Rr - c.k_sigma * f_err > 0.0;
    out.resolved.push_back(resolved);
    out.in_range.push_back(false);
  }
  return out;
}

ExponentRange exponent_range(const LocalExponent& local, double L, Closure closure, const RangeCriterion& c) {
  ExponentRange out;
  const int n = static_cast<int>(local.x.size());
  // The longest run of consecutive resolved points; '>=' prefers the later (larger-x) run on ties.
  int best_first = -1, best_len = 0;
  for (int i = 0; i < n;) {
    if (!local.resolved[static_cast<std::size_t>(i)]) {
      ++i;
      continue;
    }
    int j = i;
    while (j + 1 < n && local.resolved[static_cast<std::size_t>(j + 1)]) ++j;
    if (j - i + 1 >= best_len) {
      best_len = j - i + 1;
      best_first = i;
    }
    i = j + 1;
  }
  if (best_len < c.min_points) {
    out.reason = fmt::format(
        "the longest run of resolved points (f and 1 - f above {} sigma) has {} points, "
        "fewer than {}",
        c.k_sigma, best_len, c.min_points);
    return out;
  }
  out.run_first = best_first;
  out.run_last = best_first + best_len - 1;
  double best_p = 0.0;
  for (int j = out.run_last; j >= out.run_first + c.min_points - 1; --j) {
    const FitResult fit = line_fit(local, L, closure, out.run_first, j, "slope");
    const double pv = fit.p_value();
    const int m = j - out.run_first + 1;  // points in the fit
    // Predictive (Chow) tests of the top of [first, j]: the line fitted to the points below a top segment
    // of w_k points predicts the segment; d = logit - prediction has covariance
    // diag(sigma^2) + X_seg C_ref X_seg^T. Two statistics per segment: d^T Cov^-1 d (chi2, w_k dof) and
    // the coherent offset (1^T d)^2 / (1^T Cov 1) (chi2, 1 dof). The reference fit never sees the segment,
    // so a deviation confined to the top cannot tilt the line to hide itself. Segments w_k = w 2^k with
    // w = top_window, while the reference keeps at least max(w_k, min_points) points; Bonferroni over the
    // T tests (each at alpha/T).
    const int w = c.top_window;
    std::vector<int> scales;
    for (int wk = w; m - wk >= std::max(wk, c.min_points); wk *= 2) scales.push_back(wk);
    double p_top = 1.0;
    const double tests = 2.0 * static_cast<double>(scales.size());
    for (const int wk : scales) {
      const FitResult ref = line_fit(local, L, closure, out.run_first, j - wk, "slope");
      Eigen::MatrixXd Xs(wk, 2);
      Eigen::VectorXd d(wk), s2(wk);
      for (int q = 0; q < wk; ++q) {
        const auto u = static_cast<std::size_t>(j - wk + 1 + q);
        Xs(q, 0) = 1.0;
        Xs(q, 1) = closure_variable(closure, local.x[u], L);
        d(q) = local.logit[u] - (Xs.row(q) * ref.parameters)(0);
        s2(q) = local.logit_err[u] * local.logit_err[u];
      }
      Eigen::MatrixXd cov = Xs * ref.covariance * Xs.transpose();
      cov.diagonal() += s2;
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(cov);
      const double chi2_seg = d.dot(ldlt.solve(d));
      const Eigen::VectorXd ones = Eigen::VectorXd::Ones(wk);
      const double offset2 = std::pow(ones.dot(d), 2) / ones.dot(cov * ones);
      p_top = std::min({p_top, gsl_cdf_chisq_Q(chi2_seg, wk) * tests, gsl_cdf_chisq_Q(offset2, 1) * tests});
    }
    p_top = std::min(p_top, 1.0);  // Bonferroni-adjusted smallest p-value of the top tests (1: none fit)
    best_p = std::max(best_p, std::min(pv, p_top));
    if (pv >= c.alpha && p_top >= c.alpha) {
      out.found = true;
      out.first = out.run_first;
      out.last = j;
      out.x_lo = local.x[static_cast<std::size_t>(out.first)];
      out.x_hi = local.x[static_cast<std::size_t>(out.last)];
      out.p_value = pv;
      out.p_value_top = p_top;
      out.reason = fmt::format(
          "resolved run [{}, {}]; top cut at x = {} (p = {:.3g}, top tests p = {:.3g}, both >= {}); {} top "
          "points excluded",
          local.x[static_cast<std::size_t>(out.run_first)], local.x[static_cast<std::size_t>(out.run_last)],
          out.x_hi, pv, p_top, c.alpha, out.run_last - j);
      return out;
    }
  }
  out.reason =
      fmt::format("no top cut of the resolved run [{}, {}] gives an acceptable fit (best p = {:.3g} < {})",
                  local.x[static_cast<std::size_t>(out.run_first)],
                  local.x[static_cast<std::size_t>(out.run_last)], best_p, c.alpha);
  return out;
}

namespace {

// R smoothed by a local straight line in x over i-h..i+h (unit weights); where that is not positive (the
// far wall), the measured R. Used only for the reweighting's errors.
std::vector<double> smooth_total(const MixtureProfile& p, int h) {
  const int n = static_cast<int>(p.x.size());
  std::vector<double> out(p.x.size());
  for (int i = 0; i < n; ++i) {
    const int lo = std::max(0, i - h), hi = std::min(n - 1, i + h);
    double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
    for (int j = lo; j <= hi; ++j) {
      const auto u = static_cast<std::size_t>(j);
      S += 1;
      Sx += p.x[u];
      Sy += p.R[u];
      Sxx += p.x[u] * p.x[u];
      Sxy += p.x[u] * p.R[u];
    }
    const double det = S * Sxx - Sx * Sx;
    const auto u = static_cast<std::size_t>(i);
    const double v = det > 0.0 ? ((Sxx * Sy - Sx * Sxy) + (S * Sxy - Sx * Sy) * p.x[u]) / det : p.R[u];
    out[u] = v > 0.0 ? v : p.R[u];
  }
  return out;
}

// Local r(x_i): the straight line in ln x over the window i-h..i+h.
void local_exponents(LocalExponent& local, double L, int h) {
  const int n = static_cast<int>(local.x.size());
  local.r.assign(local.x.size(), kNaN);
  local.r_err.assign(local.x.size(), kNaN);
  for (int i = 0; i < n; ++i) {
    const int lo = std::max(0, i - h), hi = std::min(n - 1, i + h);
    int finite = 0;
    for (int j = lo; j <= hi; ++j) finite += std::isfinite(local.logit[static_cast<std::size_t>(j)]) ? 1 : 0;
    if (finite < 3 || !std::isfinite(local.logit[static_cast<std::size_t>(i)])) continue;
    const FitResult fit = line_fit(local, L, Closure::A, lo, hi, "r");
    local.r[static_cast<std::size_t>(i)] = fit.parameters(1);
    local.r_err[static_cast<std::size_t>(i)] = fit.error(1);
  }
}

}  // namespace

MixtureExponentFit fit_mixture_exponent(const MixtureProfile& profile, const ExponentOptions& options) {
  if (options.half_window < 1) throw std::invalid_argument("fit_mixture_exponent: half_window < 1");
  if (options.max_reweightings < 0) throw std::invalid_argument("fit_mixture_exponent: max_reweightings < 0");
  const bool fixed = options.fixed_first >= 0;
  if (fixed && !(options.fixed_first + 2 <= options.fixed_last &&
                 options.fixed_last < static_cast<int>(profile.x.size())))
    throw std::invalid_argument(
        fmt::format("fit_mixture_exponent: the fixed range [{}, {}] is not 3 "
                    "points in the profile",
                    options.fixed_first, options.fixed_last));
  auto choose = [&](const LocalExponent& local) {
    if (!fixed) return exponent_range(local, profile.L, Closure::A, options.range);
    ExponentRange r;
    r.found = true;
    r.first = r.run_first = options.fixed_first;
    r.last = r.run_last = options.fixed_last;
    r.x_lo = profile.x[static_cast<std::size_t>(r.first)];
    r.x_hi = profile.x[static_cast<std::size_t>(r.last)];
    r.reason = "fixed range";
    return r;
  };
  MixtureExponentFit out;
  out.local = logit_profile(profile, options.range);
  out.range = choose(out.local);
  if (out.range.found)
    out.global = line_fit(out.local, profile.L, Closure::A, out.range.first, out.range.last, "r");
  // Reweighting: errors, bias correction and resolution from the smooth fitted f instead of each noisy
  // point, until the range and r settle (r to 1e-3 of its error).
  const std::vector<double> Rs = smooth_total(profile, options.half_window);
  for (int it = 0; out.range.found && it < options.max_reweightings; ++it) {
    std::vector<double> fs;
    for (const double x : profile.x) {
      const double z = out.global.parameters(0) + out.global.parameters(1) * std::log(x / profile.L);
      fs.push_back(z > 0.0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z)));
    }
    for (std::size_t i = 0; i < fs.size(); ++i)
      if (!(profile.R[i] > 0.0))
        fs[i] = 0.5;  // no data there; any value in (0, 1) keeps the point unresolved
    LocalExponent local = logit_profile(profile, options.range, fs, Rs);
    const ExponentRange range = choose(local);
    if (!range.found) break;  // keep the last range that was found
    const FitResult global = line_fit(local, profile.L, Closure::A, range.first, range.last, "r");
    const bool settled = range.first == out.range.first && range.last == out.range.last &&
                         std::abs(global.parameters(1) - out.global.parameters(1)) < 1e-3 * global.error(1);
    out.local = std::move(local);
    out.range = range;
    out.global = global;
    out.reweightings = it + 1;
    if (settled) break;
  }
  local_exponents(out.local, profile.L, options.half_window);
  if (!out.range.found) {
    out.r = out.r_scaled = out.logit_at_L = {kNaN, kNaN};
    return out;
  }
  for (int i = out.range.first; i <= out.range.last; ++i)
    out.local.in_range[static_cast<std::size_t>(i)] = true;
  out.r = out.global.measurement(1);
  out.r_scaled = {out.global.parameters(1), out.global.error_scaled(1)};
  out.logit_at_L = out.global.measurement(0);
  return out;
}

double PhiComparison::p_value() const { return points > 0 ? gsl_cdf_chisq_Q(chi2, points) : kNaN; }

PhiComparison compare_phi(const MixtureProfile& p, Measurement r, Measurement logit_at_L, int first,
                          int last) {
  if (p.phi_up.size() != p.x.size() || p.phi_up_err.size() != p.x.size())
    throw std::invalid_argument("compare_phi: the profile has no measured phi_up with errors");
  if (first < 0 || last >= static_cast<int>(p.x.size()) || first > last)
    throw std::invalid_argument(
        fmt::format("compare_phi: the index range [{}, {}] is not in the profile", first, last));
  if (!std::isfinite(r.value)) throw std::invalid_argument("compare_phi: r is not finite");
  if (!std::isfinite(logit_at_L.value)) throw std::invalid_argument("compare_phi: logit f(L) is not finite");
  // f = 1/(1 + exp(-a) (L/x)^r) is mixture_fractions with Q_up/Q_dn = exp(a), split symmetrically.
  const double q_up = std::exp(0.5 * logit_at_L.value), q_dn = std::exp(-0.5 * logit_at_L.value);
  PhiComparison out;
  for (int k = first; k <= last; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double x = p.x[i], phi = p.phi_up[i], err = p.phi_up_err[i];
    if (!std::isfinite(phi) || !std::isfinite(err) || !(err > 0.0) || !(p.R[i] > 0.0)) continue;
    const continuum::MixtureFractions m = continuum::mixture_fractions(x, p.L, q_up, q_dn, r.value);
    // Phi_up = f + r f (1 - f) with d f/d r = f (1 - f) ln(x/L)
    const double ff = m.f_up * m.f_dn;
    const double dphi_dr = ff + (1.0 + r.value * (m.f_dn - m.f_up)) * ff * std::log(x / p.L);
    // pointwise: the measured f of this column, sigma_f^2 = ((1-f)^2 s_up^2 + f^2 s_dn^2 - 2 f (1-f) c)/R^2
    const double R = p.R[i], f = p.R_up[i] / R, g = 1.0 - f;
    const double cov = p.cov_up_dn.empty() ? 0.0 : p.cov_up_dn[i];
    const double var_f = std::max(0.0, g * g * p.R_up_err[i] * p.R_up_err[i] +
                                           f * f * p.R_dn_err[i] * p.R_dn_err[i] - 2.0 * f * g * cov) /
                         (R * R);
    const double local = f + r.value * f * g;
    const double local_err = std::abs(1.0 + r.value * (1.0 - 2.0 * f)) * std::sqrt(var_f);
    out.x.push_back(x);
    out.measured.push_back(phi);
    out.measured_err.push_back(err);
    out.local.push_back(local);
    out.local_err.push_back(local_err);
    out.predicted.push_back(m.phi_up);
    out.predicted_dn.push_back(m.phi_dn);
    out.band.push_back(std::abs(dphi_dr) * r.error);
    out.chi2 += (phi - local) * (phi - local) / (err * err + local_err * local_err);
    out.chi2_closed += (phi - m.phi_up) * (phi - m.phi_up) / (err * err);
    ++out.points;
  }
  return out;
}

ClosureFits fit_closures(const LocalExponent& local, double L, int first, int last) {
  if (first < 0 || last >= static_cast<int>(local.x.size()) || last - first < 2)
    throw std::invalid_argument(
        fmt::format("fit_closures: the index range [{}, {}] needs 3 points in the profile", first, last));
  ClosureFits out;
  out.closure_a = line_fit(local, L, Closure::A, first, last, "r");
  out.closure_b = line_fit(local, L, Closure::B, first, last, "s");
  out.first = first;
  out.last = last;
  return out;
}

ExponentRange closure_range(const LocalExponent& local, double L, const RangeCriterion& c) {
  const ExponentRange a = exponent_range(local, L, Closure::A, c);
  const ExponentRange b = exponent_range(local, L, Closure::B, c);
  if (a.found && b.found) return a.last >= b.last ? a : b;
  return a.found ? a : b;
}

}  // namespace silofill::compare
