// The segregation exponent r of a binary mixture from the rolling-layer profiles R_up, R_dn, R (physics.md
// §2.3, the paper's Eqs. 4-7 and Fig. 5). With f = R_up/R, closure A gives x f' = r f (1 - f), i.e.
//
//   logit f = ln(f/(1 - f)) = ln(R_up/R_dn) = a + r ln(x/L),    a = ln(Q_up/Q_dn) in theory,
//
// so r(x) = d logit f / d ln x. Closure B gives logit f = a + s (x - L)/L instead (s = gamma psi L/v).
//
// Errors by first-order propagation from sigma_up, sigma_dn and cov(R_up, R_dn) (0 unless given):
//   sigma_logit^2 = sigma_up^2/R_up^2 + sigma_dn^2/R_dn^2 - 2 cov/(R_up R_dn),  sigma_f = f (1 - f)
//   sigma_logit,
// and the second-order bias correction logit = ln(R_up/R_dn) + (sigma_up^2/R_up^2 - sigma_dn^2/R_dn^2)/2.
// Reweighting: a first pass evaluates these with the measured R_up, R_dn; then, until the range and r
// settle, with the smooth R_s f, R_s (1 - f) of the last global fit, R_s a local straight-line smoothing of
// R over the same 2h+1 points as the local r. Weights and selection computed from each
// point's own noisy value correlate with its noise: an upward fluctuation gets more weight and passes the
// resolution cut more easily, which biased r by -0.4 to -0.5 sigma_r on synthetic profiles (measured over
// 2000 realisations; -0.01 sigma_r with smooth weights and the correction).
// (On the lattice R_dn = R - R_up per member, so R_up and R_dn of the ensemble means are correlated; pass
// their covariance, or use the bootstrap over members, which needs none.)
//
// Estimators and the range criterion (all automatic; docs/fits.md):
//   local r(x_i):  weighted straight-line fit of logit f against ln x over the points i-h..i+h (h =
//                  half_window) that have a finite logit, at least 3 of them; unscaled error. Neighbouring
//                  r(x_i) share points and are correlated.
//   resolved:      R_up > 0, R_dn > 0 and both f - k sigma_f > 0 and (1 - f) - k sigma_f > 0 (k = k_sigma):
//                  both species present at k standard errors, where the linearised logit error holds.
//   run:           the longest run of consecutive resolved points (ties: the one at larger x). Its lower end
//                  is x_lo; noisy edges (f -> 0 at the far wall, or 1 - f -> 0) fall outside it.
//   top cut:       x_hi = the largest x_j of the run such that the straight-line fit of logit f against the
//                  model's variable (ln x for r) over [x_lo, x_j], with at least min_points points,
//                  (i) has chi2 p-value >= alpha (the power law holds over the range), and
//                  (ii) predicts its own top: for top segments of w_k = top_window 2^k points (as long as
//                  the points below keep >= max(w_k, min_points)), the line fitted to the points below the
//                  segment predicts it (a Chow predictive test: d = logit - prediction, Cov(d) =
//                  diag(sigma^2) + X_seg C X_seg^T; statistics d^T Cov^-1 d ~ chi2(w_k) and the coherent
//                  offset (1^T d)^2/(1^T Cov 1) ~ chi2(1)), every test passing at alpha/T (Bonferroni over
//                  the T tests). (ii) finds a deviation confined to the top, which (i) dilutes over a long
//                  range and which a fit that includes the segment partly absorbs by tilting.
//                  The points above x_hi form the top region, where the feed boundary dominates. No j
//                  passes: no range (found = false).
//                  Limitation (measured over 500 synthetic profiles, docs/fits.md): a smooth top deviation
//                  below the detection level still biases r; for D exp(-(L - x)/10) with D = 33 sigma_logit
//                  at x = L the cut leaves points with z <~ 2 sigma and r comes out ~1.7 sigma_r high on
//                  average.
//   global r:      the fit of logit f against ln(x/L) over [x_lo, x_hi] (closure A).
#pragma once

#include <string>
#include <vector>

#include "silofill/compare/nonlinear_fit.hpp"

namespace silofill::compare {

struct MixtureProfile {
  std::vector<double> x;                                  // column positions in (0, L]
  std::vector<double> R_up, R_up_err, R_dn, R_dn_err, R;  // R = R_up + R_dn (checked to 1e-9 relative)
  std::vector<double> cov_up_dn;                          // cov(R_up, R_dn) per column; empty: 0
  std::vector<double> phi_up, phi_up_err;  // measured deposit composition (optional; NaN entries skipped)
  double L = 200.0, Q_up = 0.15, Q_dn = 0.15;
};

struct RangeCriterion {
  double k_sigma = 3.0;  // resolved: f and 1 - f exceed k_sigma sigma_f
  double alpha = 0.01;   // top cut: smallest accepted chi2 p-value
  int min_points = 5;    // smallest range
  int top_window = 7;    // smallest top segment of test (ii)
};

struct ExponentOptions {
  int half_window = 3;        // local r over 2 h + 1 points
  int max_reweightings = 10;  // reweighting passes (0: errors from the measured points only)
  RangeCriterion range;
  // A given range (profile indices, inclusive) instead of the criterion, e.g. the full ensemble's range
  // in the bootstrap's resamples. -1: the criterion chooses.
  int fixed_first = -1, fixed_last = -1;
};

// logit f against what: closure A (power law) or closure B (exponential).
enum class Closure { A, B };

struct ExponentRange {
  bool found = false;
  std::string reason;                 // why not found, or how it was chosen
  int run_first = -1, run_last = -1;  // the resolved run, indices into the profile (inclusive)
  int first = -1, last = -1;          // the accepted range, indices (inclusive)
  double x_lo = 0.0, x_hi = 0.0;
  double p_value = 0.0;      // of the accepted fit (i)
  double p_value_top = 0.0;  // Bonferroni-adjusted smallest p-value of the top tests (ii); 1 if none fit
};

struct LocalExponent {
  std::vector<double> x, f, f_err, logit, logit_err;  // logit = NaN where R_up or R_dn <= 0
  std::vector<double> r, r_err;                       // NaN where fewer than 3 window points have a logit
  std::vector<bool> resolved, in_range;
};

struct MixtureExponentFit {
  LocalExponent local;
  ExponentRange range;
  FitResult global;        // closure A over the range: parameters "a" (logit f at x = L) and "r"
  Measurement r;           // unscaled error (sigma from the profiles taken as right)
  Measurement r_scaled;    // error scaled by sqrt(chi2/dof)
  Measurement logit_at_L;  // a, against ln(Q_up/Q_dn) of the feed
  int reweightings = 0;    // reweighting passes done
};

// Throws std::invalid_argument for mismatched lengths, non-finite or non-positive x, x > L, negative or
// non-finite profile values, sigma <= 0, R != R_up + R_dn, non-positive Q_up, Q_dn or L, or bad options.
// A profile without an accepted range is not an error: range.found = false, global left empty, r NaN.
MixtureExponentFit fit_mixture_exponent(const MixtureProfile& profile, const ExponentOptions& options = {});

// The range criterion alone for either closure (the top cut uses the closure's variable).
ExponentRange exponent_range(const LocalExponent& local, double L, Closure closure, const RangeCriterion& c);

// Phi_up predicted from r against the measured Phi_up over the profile indices [first, last] where phi_up
// and phi_up_err are finite and phi_up_err > 0 (paper Fig. 4b; Phi_dn = 1 - Phi_up on both sides, so it
// adds nothing). Two predictions:
//   pointwise (Eq. 6 as the paper writes it): Phi_up = (1 + r R_dn/R) R_up/R with the measured f = R_up/R
//     of the same column; chi2 = sum (Phi_meas - Phi_pred)^2/(sigma_Phi^2 + (dPhi/df sigma_f)^2), sigma_f
//     from sigma_up, sigma_dn and cov(R_up, R_dn). This tests the closure-A relation Phi = f + r f (1 - f)
//     itself, whatever the feed at L.
//   closed form (Eqs. 4-7): f = 1/(1 + exp(-(a + r ln(x/L)))) with the fitted intercept a = logit f(L)
//     (not the feed's ln(Q_up/Q_dn): the lattice's f at L differs from Q_up/Q); chi2_closed with sigma_Phi.
// dof = points for both (r and a come from R, not from Phi). band = |dPhi_closed/dr| sigma_r: the closed
// form's own error from r (fully correlated across x, so not in chi2).
struct PhiComparison {
  std::vector<double> x, measured, measured_err;
  std::vector<double> local, local_err;               // pointwise prediction and its error (from sigma_f)
  std::vector<double> predicted, predicted_dn, band;  // closed form
  double chi2 = 0.0, chi2_closed = 0.0;
  int points = 0;
  double chi2_per_point() const { return points > 0 ? chi2 / points : 0.0; }
  double chi2_closed_per_point() const { return points > 0 ? chi2_closed / points : 0.0; }
  double p_value() const;  // of chi2 (pointwise)
};
PhiComparison compare_phi(const MixtureProfile& profile, Measurement r, Measurement logit_at_L, int first,
                          int last);

// Closure A and closure B fitted to logit f over [first, last] (both 2 parameters: "a" = logit f at L and
// "r" resp. "s"), for model selection. Pass the first-pass logit_profile (errors from the measured points):
// the reweighted one of fit_mixture_exponent uses closure A's smooth fit and would favour A. closure_range()
// gives a range fair to both: the resolved run cut at the larger of the two closures' top cuts (the top
// region is where neither closure fits).
struct ClosureFits {
  FitResult closure_a, closure_b;
  int first = -1, last = -1;
};
ClosureFits fit_closures(const LocalExponent& local, double L, int first, int last);
ExponentRange closure_range(const LocalExponent& local, double L, const RangeCriterion& c);

// logit f and its error per point, f and sigma_f, and the resolution flags, with the checks of
// fit_mixture_exponent; r left empty. With f_smooth (one value in (0, 1) per point) and R_smooth (> 0) the
// errors, the bias correction and the resolution use R_smooth f_smooth and R_smooth (1 - f_smooth) in place
// of the measured R_up, R_dn.
LocalExponent logit_profile(const MixtureProfile& profile, const RangeCriterion& c,
                            const std::vector<double>& f_smooth = {},
                            const std::vector<double>& R_smooth = {});

}  // namespace silofill::compare
