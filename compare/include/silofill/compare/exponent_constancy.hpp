// Is r(x) constant? (issue 9: the paper's "limits of the theory"; physics.md §2.3: more elastic media make
// r(x) non-constant.) A measure of how much r(x) varies that does not shrink as the data grow: the
// automatic r range of fit_mixture_exponent does shrink, because a longer ensemble resolves smaller
// deviations from a straight logit f against ln x and its top cut moves down.
//
// Over a fixed window [lo L, hi L] (default the study's profile window [0.1 L, 0.9 L]) cut into K segments
// of equal width in ln x (default 6, each a factor (hi/lo)^(1/K) = 1.44 long):
//   segment exponent r_k:  weighted straight-line fit of logit f against ln(x/L) over the segment's
//                          resolved points (both species present at k_sigma, see logit_profile), at least
//                          min_points of them; the fit's own (unscaled) error. Fewer points: NaN.
//   mean r:                the weighted mean of the r_k, w_k = 1/sigma_k^2.
//   chi2, p:               of "r is the same in every segment" (K_used - 1 degrees of freedom): a test,
//                          whose power grows with the data.
//   spread tau:            the DerSimonian-Laird estimate of the scatter of the r_k beyond their errors
//                          (DerSimonian & Laird, Control. Clin. Trials 7, 177 (1986)):
//                          tau^2 = max(0, (chi2 - (K_used - 1)) / (S1 - S2/S1)), S1 = sum w, S2 = sum w^2,
//                          an estimate of the variance of the true r_k about their mean, unbiased before
//                          the truncation at 0. tau converges to the true variation as the data grow.
//   relative spread:       tau / |mean r|, the number the validity map shows: r(x) is constant to within
//                          this fraction over the window.
// Neighbouring columns of a lattice profile are correlated, which the fit errors ignore; the study's
// bootstrap over members gives the r_k and the relative spread errors that include it (study.hpp).
#pragma once

#include <vector>

#include "silofill/compare/mixture_exponent.hpp"
#include "silofill/compare/nonlinear_fit.hpp"

namespace silofill::compare {

struct ConstancyOptions {
  double lo = 0.1, hi = 0.9;  // the window, fractions of L
  int segments = 6;
  int min_points = 4;  // per segment
};

struct ExponentSegment {
  double x_lo = 0, x_hi = 0;  // the segment's edges
  double x_mid = 0;           // geometric mean of the edges
  int points = 0;             // resolved points fitted
  Measurement r{0, 0};        // NaN where fewer than min_points
};

struct ExponentConstancy {
  std::vector<ExponentSegment> segments;  // all K, far wall first
  int used = 0;                           // segments with an r
  Measurement mean{0, 0};                 // weighted mean of the r_k
  double chi2 = 0, p_value = 0;           // constant r over the used segments
  int dof = 0;
  double spread = 0;           // tau (DerSimonian-Laird), >= 0
  double relative_spread = 0;  // tau / |mean|
  bool ok() const { return used >= 2; }
};

// Throws std::invalid_argument for L <= 0, 0 < lo < hi <= 1 violated, segments < 2 or min_points < 3.
// Fewer than two usable segments is not an error: ok() is false, the numbers NaN.
ExponentConstancy exponent_constancy(const LocalExponent& local, double L, const ConstancyOptions& options = {});

// The DerSimonian-Laird tau of values v_k with standard errors s_k > 0 (the pieces above; exposed for tests).
struct Heterogeneity {
  Measurement mean{0, 0};
  double chi2 = 0, tau = 0;
  int dof = 0;
};
Heterogeneity heterogeneity(const std::vector<double>& v, const std::vector<double>& s);

}  // namespace silofill::compare
