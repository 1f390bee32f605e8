#include "silofill/compare/mixture_exponent.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "silofill/compare/model_selection.hpp"
#include "silofill/continuum/mixture.hpp"

namespace silofill::compare {
namespace {

// Synthetic rolling layers of a binary mixture: R = Q x/(v0 L) (Q = 0.3, v0 = 0.9, L = 200), split by the
// closure-A fraction f = 1/(1 + (Q_dn/Q_up)(L/x)^r) with r = 0.5 (continuum::mixture_fractions), or by the
// closure-B fraction (logit f linear in x). Errors per species sigma = 0.001 + 1% of R_alpha (a floor, as
// an ensemble's standard error has, plus a relative part), Gaussian noise of that sigma. An optional top
// distortion adds D exp(-(L - x)/w) to logit f: a feed-boundary region of width ~w next to the pouring wall.
constexpr double kL = 200.0, kQup = 0.15, kQdn = 0.15, kV0 = 0.9, kR = 0.5;

struct Truth {
  std::vector<double> f, z;  // true f; distortion in units of the true sigma_logit
  int first_resolved = -1;   // first x where the true f, 1 - f exceed 3 sigma_f
};

enum class Law { power, exponential };

MixtureProfile synthetic(std::mt19937_64& rng, double noise, Law law = Law::power, double D = 0.0,
                         double w = 10.0, Truth* truth = nullptr, double r = kR, double s_b = 3.0) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  MixtureProfile p;
  p.L = kL;
  p.Q_up = kQup;
  p.Q_dn = kQdn;
  for (int b = 0; b < 200; ++b) {
    const double x = b + 0.5, R = (kQup + kQdn) * x / (kV0 * kL);
    double logit = law == Law::power ? std::log(kQup / kQdn) + r * std::log(x / kL)
                                     : std::log(kQup / kQdn) + s_b * (x - kL) / kL;
    if (law == Law::power) {  // through the library's closed form, as a check of the logit form above
      const continuum::MixtureFractions m = continuum::mixture_fractions(x, kL, kQup, kQdn, r);
      logit = std::log(m.f_up / m.f_dn);
    }
    const double dist = D * std::exp(-(kL - x) / w);
    const double f = 1.0 / (1.0 + std::exp(-(logit + dist)));
    const double up = R * f, dn = R * (1.0 - f), su = 0.001 + 0.01 * up, sd = 0.001 + 0.01 * dn;
    if (truth) {
      const double sl = std::sqrt(su * su / (up * up) + sd * sd / (dn * dn));
      truth->f.push_back(f);
      truth->z.push_back(dist / sl);
      const double sf = f * (1.0 - f) * sl;
      if (truth->first_resolved < 0 && f - 3.0 * sf > 0.0 && 1.0 - f - 3.0 * sf > 0.0)
        truth->first_resolved = b;
    }
    const double nu = std::max(0.0, up + noise * su * gauss(rng)),
                 nd = std::max(0.0, dn + noise * sd * gauss(rng));
    p.x.push_back(x);
    p.R_up.push_back(nu);
    p.R_dn.push_back(nd);
    p.R.push_back(nu + nd);
    p.R_up_err.push_back(su);
    p.R_dn_err.push_back(sd);
  }
  return p;
}

// r within 4 standard errors (two-sided Gaussian probability 6e-5); logit f(L) against ln(Q_up/Q_dn) = 0
// likewise.
TEST(MixtureExponent, RecoversTheExponent) {
  std::mt19937_64 rng(31);
  const MixtureProfile p = synthetic(rng, 1.0);
  const MixtureExponentFit fit = fit_mixture_exponent(p);
  ASSERT_TRUE(fit.range.found) << fit.range.reason;
  EXPECT_LT(std::abs(fit.r.value - kR), 4.0 * fit.r.error);
  EXPECT_LT(std::abs(fit.logit_at_L.value), 4.0 * fit.logit_at_L.error);
  EXPECT_GT(fit.reweightings, 0);
  EXPECT_EQ(fit.global.names[1], "r");
  std::cout << "[measured] r = " << fit.r.value << " +- " << fit.r.error << " (scaled " << fit.r_scaled.error
            << "), range [" << fit.range.x_lo << ", " << fit.range.x_hi << "], chi2/dof "
            << fit.global.chi2_per_dof() << ", " << fit.reweightings << " reweightings\n";
}

// Errors right and no bias: N = 1000 realisations; the pulls of the global r and of the local r at
// x = 100.5 have std within 10% of 1 (4.5 standard errors of a sample std) and mean within 0.13 (4/sqrt(N)).
// (Without the reweighting the global pull mean was -0.65: see mixture_exponent.hpp.)
TEST(MixtureExponent, PullsOfGlobalAndLocalExponent) {
  std::mt19937_64 rng(32);
  const int N = 1000;
  double s[2] = {}, s2[2] = {};
  for (int t = 0; t < N; ++t) {
    const MixtureExponentFit fit = fit_mixture_exponent(synthetic(rng, 1.0));
    ASSERT_TRUE(fit.range.found) << fit.range.reason;
    const double pulls[2] = {(fit.r.value - kR) / fit.r.error,
                             (fit.local.r[100] - kR) / fit.local.r_err[100]};
    for (int j = 0; j < 2; ++j) {
      s[j] += pulls[j];
      s2[j] += pulls[j] * pulls[j];
    }
  }
  for (int j = 0; j < 2; ++j) {
    const double mean = s[j] / N, sd = std::sqrt(s2[j] / N - mean * mean);
    EXPECT_NEAR(mean, 0.0, 0.13) << j;
    EXPECT_NEAR(sd, 1.0, 0.10) << j;
    std::cout << "[measured] " << (j == 0 ? "global" : "local (x = 100.5)") << " r pull: mean " << mean
              << " sd " << sd << "\n";
  }
}

// Noise-free profiles with tiny errors (1e-9 relative, so the bias correction is 1e-18): logit f is exactly
// linear in ln x and every local r equals r to the round-off of a 7-point fit in ln x (1e-9 is generous).
TEST(MixtureExponent, NoiseFreeLocalExponentIsExact) {
  std::mt19937_64 rng(33);
  MixtureProfile p = synthetic(rng, 0.0);
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    p.R_up_err[i] = 1e-9 * p.R_up[i];
    p.R_dn_err[i] = 1e-9 * p.R_dn[i];
  }
  const MixtureExponentFit fit = fit_mixture_exponent(p);
  ASSERT_TRUE(fit.range.found) << fit.range.reason;
  for (std::size_t i = 0; i < p.x.size(); ++i) EXPECT_NEAR(fit.local.r[i], kR, 1e-9) << p.x[i];
  EXPECT_NEAR(fit.r.value, kR, 1e-9);
  EXPECT_EQ(fit.range.first, 0);
  EXPECT_EQ(fit.range.last, 199);
}

// The range criterion on noisy data with a feed-boundary distortion D = 1, w = 10 (33 sigma at x = L):
// (a) the low end follows the true resolution edge (where the true f, 1 - f exceed 3 sigma_f): over 1000
//     seeds the found first index was within [-1, +3] of the true one every time; required |diff| <= 3;
// (b) the top region is excluded: the accepted range included a point with distortion z > 4 (in true
//     sigma_logit) in 1 of 1000 seeds, and excluded more than twice the z >= 1 region in 2 of 1000;
// (c) without the distortion nothing is cut at the top (false alarms: 9 of 500 seeds) and the range runs
//     to x = L.
TEST(MixtureExponent, RangeCriterionExcludesTheTopRegionAndNoisyEdge) {
  std::mt19937_64 rng(34);
  Truth truth;
  const MixtureProfile p = synthetic(rng, 1.0, Law::power, 1.0, 10.0, &truth);
  const MixtureExponentFit fit = fit_mixture_exponent(p);
  ASSERT_TRUE(fit.range.found) << fit.range.reason;
  EXPECT_LE(std::abs(fit.range.first - truth.first_resolved), 3)
      << fit.range.first << " " << truth.first_resolved;
  EXPECT_FALSE(fit.local.resolved[static_cast<std::size_t>(fit.range.first - 1)]);
  for (int i = fit.range.first; i <= fit.range.last; ++i) {
    EXPECT_TRUE(fit.local.resolved[static_cast<std::size_t>(i)]);
    EXPECT_TRUE(fit.local.in_range[static_cast<std::size_t>(i)]);
    EXPECT_LT(truth.z[static_cast<std::size_t>(i)], 4.0) << p.x[static_cast<std::size_t>(i)];
  }
  int z1 = 0;
  for (const double z : truth.z) z1 += z >= 1.0 ? 1 : 0;
  const int excluded = 199 - fit.range.last;
  EXPECT_GT(excluded, 0);
  EXPECT_LE(excluded, 2 * z1);
  std::cout << "[measured] top: " << excluded << " points excluded, " << z1
            << " with z >= 1; z at x_hi = " << truth.z[static_cast<std::size_t>(fit.range.last)]
            << "; r = " << fit.r.value << " +- " << fit.r.error
            << " (bias from the undetected part of the distortion)\n"
            << "[measured] " << fit.range.reason << "\n";

  Truth clean_truth;
  const MixtureProfile clean = synthetic(rng, 1.0, Law::power, 0.0, 10.0, &clean_truth);
  const MixtureExponentFit c = fit_mixture_exponent(clean);
  ASSERT_TRUE(c.range.found) << c.range.reason;
  EXPECT_EQ(c.range.last, 199) << c.range.reason;
  EXPECT_LE(std::abs(c.range.first - clean_truth.first_resolved), 3);
}

// Closure A data and closure B data (logit f linear in x, s = 3): the model selection prefers the
// generating closure decisively (margin > 10) on a range fair to both (closure_range), and for B data the
// closure-A range is no longer the whole resolved run. The AIC differences are ~450 and ~1200 here; their
// noise is ~2 sqrt(dAIC) ~ 40-70 (the misfit's projection on the noise), so the margin requirement is safe.
TEST(MixtureExponent, ClosureSelectionPicksTheGeneratingClosure) {
  std::mt19937_64 rng(35);
  for (const Law law : {Law::power, Law::exponential}) {
    const MixtureProfile p = synthetic(rng, 1.0, law);
    const LocalExponent local = logit_profile(p, {});
    const ExponentRange range = closure_range(local, kL, {});
    ASSERT_TRUE(range.found) << range.reason;
    const ClosureFits fits = fit_closures(local, kL, range.first, range.last);
    const ModelTable table = closure_table(fits);
    EXPECT_EQ(table.best, law == Law::power ? 0 : 1) << to_text(table);
    EXPECT_GT(table.margin, 10.0) << to_text(table);
    std::cout << "[measured] " << (law == Law::power ? "closure A data" : "closure B data") << ":\n"
              << to_text(table);
  }
  const MixtureProfile b = synthetic(rng, 1.0, Law::exponential);
  const MixtureExponentFit fit = fit_mixture_exponent(b);
  if (fit.range.found) {
    EXPECT_LT(fit.range.last - fit.range.first, fit.range.run_last - fit.range.run_first);
  }
}

// Phi_up predicted from the fitted r against a measured Phi_up (theory + Gaussian noise 0.01). The data's
// f(L) is that of the feed kQup/kQdn, but the profile claims a feed twice as rich in up: neither prediction
// may use the claimed feed (the lattice's f(L) is not Q_up/Q either). Pointwise: chi2 of the n points is
// n +- sqrt(2n) (the measured f's error is in the denominator); 4 sqrt(2n) bounds it. Closed form with the
// fitted a: chi2 is n plus the prediction's own error sum (band/sigma)^2 (a and r fitted); 4 sqrt(2n) + 2 sum
// (band/sigma)^2 bounds it. A wrong r (0.3) is rejected by both: chi2 > 10 n.
TEST(MixtureExponent, PhiPredictedFromRAgainstMeasuredPhi) {
  std::mt19937_64 rng(36);
  MixtureProfile p = synthetic(rng, 1.0);
  std::normal_distribution<double> gauss(0.0, 0.01);
  for (const double x : p.x) {
    p.phi_up.push_back(continuum::mixture_fractions(x, kL, kQup, kQdn, kR).phi_up + gauss(rng));
    p.phi_up_err.push_back(0.01);
  }
  p.phi_up[3] = std::nan("");  // a column where nothing deposited: skipped
  const MixtureExponentFit fit = fit_mixture_exponent(p);
  ASSERT_TRUE(fit.range.found);
  p.Q_up = 2.0 * kQup;  // the claimed feed, not the data's
  const PhiComparison cmp = compare_phi(p, fit.r, fit.logit_at_L, 0, 199);
  EXPECT_EQ(cmp.points, 199);
  const double bound = 4.0 * std::sqrt(2.0 * cmp.points);
  EXPECT_LT(std::abs(cmp.chi2 - cmp.points), bound);
  double band2 = 0.0;
  for (const double b : cmp.band) band2 += (b / 0.01) * (b / 0.01);
  EXPECT_LT(std::abs(cmp.chi2_closed - cmp.points), bound + 2.0 * band2);
  EXPECT_NEAR(cmp.predicted[50] + cmp.predicted_dn[50], 1.0, 1e-15);
  // pointwise: f + r f (1 - f) of the column's own f, its error |1 + r (1 - 2 f)| sigma_f
  {
    const std::size_t i = 60;  // cmp index 59 (index 3 skipped)
    const double f = p.R_up[i] / p.R[i];
    EXPECT_DOUBLE_EQ(cmp.x[59], p.x[i]);
    EXPECT_NEAR(cmp.local[59], f + fit.r.value * f * (1 - f), 1e-15);
    const double sf = std::hypot((1 - f) * p.R_up_err[i], f * p.R_dn_err[i]) / p.R[i];
    EXPECT_NEAR(cmp.local_err[59], std::abs(1 + fit.r.value * (1 - 2 * f)) * sf, 1e-12 * sf);
  }
  // the band is |dPhi/dr| sigma_r: against a central difference of the closed form (h = 1e-5: error h^2)
  const double x = cmp.x[50], h = 1e-5, q = std::exp(0.5 * fit.logit_at_L.value);
  const double num = (continuum::mixture_fractions(x, kL, q, 1 / q, fit.r.value + h).phi_up -
                      continuum::mixture_fractions(x, kL, q, 1 / q, fit.r.value - h).phi_up) /
                     (2 * h);
  EXPECT_NEAR(cmp.band[50], std::abs(num) * fit.r.error, 1e-8 * cmp.band[50] + 1e-14);
  const PhiComparison wrong = compare_phi(p, {0.3, 0.01}, fit.logit_at_L, 0, 199);
  EXPECT_GT(wrong.chi2, 10.0 * wrong.points);
  EXPECT_GT(wrong.chi2_closed, 10.0 * wrong.points);
  std::cout << "[measured] Phi chi2 pointwise = " << cmp.chi2 << ", closed form = " << cmp.chi2_closed
            << " for " << cmp.points << " points (p = " << cmp.p_value() << "); with r = 0.3: " << wrong.chi2
            << ", " << wrong.chi2_closed << "\n";
}

// The logit's error with a covariance between R_up and R_dn, and the second-order correction.
TEST(MixtureExponent, LogitErrorPropagation) {
  MixtureProfile p;
  p.L = 10.0;
  p.x = {1.0, 2.0, 3.0};
  p.R_up = {0.2, 0.3, 0.4};
  p.R_dn = {0.6, 0.5, 0.4};
  p.R = {0.8, 0.8, 0.8};
  p.R_up_err = {0.02, 0.02, 0.02};
  p.R_dn_err = {0.03, 0.03, 0.03};
  p.cov_up_dn = {-0.0003, 0.0, 0.0002};
  const LocalExponent l = logit_profile(p, {});
  const double var0 = 0.02 * 0.02 / 0.04 + 0.03 * 0.03 / 0.36 + 2 * 0.0003 / (0.2 * 0.6);
  EXPECT_NEAR(l.logit_err[0], std::sqrt(var0), 1e-15);
  EXPECT_NEAR(l.logit[0], std::log(0.2 / 0.6) + 0.5 * (0.01 - 0.0025), 1e-15);
  EXPECT_NEAR(l.f_err[0], 0.25 * 0.75 * std::sqrt(var0), 1e-15);
  EXPECT_NEAR(l.f[0], 0.25, 1e-15);
  p.cov_up_dn[2] = 0.01;  // variance of the logit negative: invalid
  EXPECT_THROW(logit_profile(p, {}), std::invalid_argument);
}

TEST(MixtureExponent, NoRangeIsReportedNotThrown) {
  std::mt19937_64 rng(37);
  MixtureProfile p = synthetic(rng, 1.0);
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    p.R_up_err[i] = 10.0 * p.R_up[i] + 1.0;  // nothing resolved
    p.R_dn_err[i] = 10.0 * p.R_dn[i] + 1.0;
  }
  MixtureExponentFit fit;
  ASSERT_NO_THROW(fit = fit_mixture_exponent(p));
  EXPECT_FALSE(fit.range.found);
  EXPECT_TRUE(std::isnan(fit.r.value));
  EXPECT_NE(fit.range.reason.find("resolved"), std::string::npos) << fit.range.reason;
}

TEST(MixtureExponent, BadInputThrows) {
  std::mt19937_64 rng(38);
  const MixtureProfile good = synthetic(rng, 1.0);
  auto expect_invalid = [](const MixtureProfile& p, const std::string& part) {
    try {
      fit_mixture_exponent(p);
      ADD_FAILURE() << "no exception for " << part;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  MixtureProfile p = good;
  p.R_dn.pop_back();
  expect_invalid(p, "R_dn has 199 entries for 200 columns");
  p = good;
  p.R[10] += 0.01;
  expect_invalid(p, "R[10]");
  p = good;
  p.x[5] = 300.0;
  expect_invalid(p, "x[5] = 300 is not in (0, L]");
  p = good;
  p.x[6] = p.x[5];
  expect_invalid(p, "not increasing at index 6");
  p = good;
  p.R_up_err[7] = -1.0;
  expect_invalid(p, "index 7");
  p = good;
  p.Q_dn = 0.0;
  expect_invalid(p, "Q_dn");
  ExponentOptions o;
  o.range.alpha = 1.5;
  EXPECT_THROW(fit_mixture_exponent(good, o), std::invalid_argument);
  o = {};
  o.half_window = 0;
  EXPECT_THROW(fit_mixture_exponent(good, o), std::invalid_argument);
  EXPECT_THROW(compare_phi(good, {0.5, 0.01}, {0.0, 0.1}, 0, 10), std::invalid_argument);  // no measured Phi
  EXPECT_THROW(fit_closures(logit_profile(good, {}), kL, 5, 6), std::invalid_argument);
}

}  // namespace
}  // namespace silofill::compare
