#include "silofill/compare/exponent_constancy.hpp"

#include <gsl/gsl_cdf.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace silofill::compare {
namespace {

constexpr double kL = 200.0;

// A logit profile on the columns x = b + 0.5 (b = 0..199): logit f = a + r u + c u^2 with u = ln(x/L),
// every point resolved, errors sigma (plus Gaussian noise of that sigma when rng is given).
LocalExponent profile(double r, double c, double sigma, std::mt19937_64* rng = nullptr) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  LocalExponent l;
  for (int b = 0; b < 200; ++b) {
    const double x = b + 0.5, u = std::log(x / kL);
    l.x.push_back(x);
    l.logit.push_back(-0.3 + r * u + c * u * u + (rng ? sigma * gauss(*rng) : 0.0));
    l.logit_err.push_back(sigma);
    l.resolved.push_back(true);
  }
  return l;
}

TEST(ExponentConstancy, APowerLawHasTheSameExponentInEverySegmentAndNoSpread) {
  const ExponentConstancy c = exponent_constancy(profile(0.45, 0.0, 0.01), kL);
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(c.segments.size(), 6u);
  EXPECT_EQ(c.used, 6);
  EXPECT_NEAR(c.segments.front().x_lo, 20.0, 1e-12);
  EXPECT_NEAR(c.segments.back().x_hi, 180.0, 1e-12);
  for (const ExponentSegment& s : c.segments) {
    EXPECT_NEAR(s.r.value, 0.45, 1e-10);
    EXPECT_GE(s.points, 4);
    EXPECT_NEAR(s.x_mid, std::sqrt(s.x_lo * s.x_hi), 1e-12);
  }
  EXPECT_NEAR(c.mean.value, 0.45, 1e-10);
  EXPECT_NEAR(c.chi2, 0.0, 1e-12);
  EXPECT_EQ(c.spread, 0.0);
  EXPECT_EQ(c.relative_spread, 0.0);
  EXPECT_NEAR(c.p_value, 1.0, 1e-12);
}

// A quadratic in u: the straight line fitted to a segment's points (equal errors) has the slope
// r + c cov(u, u^2)/var(u) over those points, exactly.
TEST(ExponentConstancy, ACurvedLogitGivesEachSegmentTheSlopeOfItsPoints) {
  const double r = 0.5, curv = 0.2;
  const LocalExponent l = profile(r, curv, 0.01);
  const ExponentConstancy c = exponent_constancy(l, kL);
  ASSERT_TRUE(c.ok());
  for (std::size_t k = 0; k < c.segments.size(); ++k) {
    const ExponentSegment& s = c.segments[k];
    std::vector<double> u;
    for (double x : l.x)
      if (x >= s.x_lo && (k + 1 == c.segments.size() ? x <= s.x_hi : x < s.x_hi)) u.push_back(std::log(x / kL));
    ASSERT_EQ(static_cast<int>(u.size()), s.points);
    double mu = 0, mu2 = 0;
    for (double v : u) {
      mu += v / u.size();
      mu2 += v * v / u.size();
    }
    double cov = 0, var = 0;
    for (double v : u) {
      cov += (v - mu) * (v * v - mu2);
      var += (v - mu) * (v - mu);
    }
    EXPECT_NEAR(s.r.value, r + curv * cov / var, 1e-9) << "segment " << k;
  }
  // r(x) = r + 2 c ln(x/L) runs from 0.5 - 0.92 to 0.5 - 0.04 over the window: a large spread.
  EXPECT_GT(c.relative_spread, 0.5);
  EXPECT_LT(c.p_value, 1e-10);
}

TEST(ExponentConstancy, HeterogeneityMatchesTheFormulaByHand) {
  // v = {0, 4}, unit errors: mean 2, chi2 = 8, dof 1, S1 - S2/S1 = 2 - 2/2 = 1, tau^2 = 7.
  const Heterogeneity h = heterogeneity({0.0, 4.0}, {1.0, 1.0});
  EXPECT_DOUBLE_EQ(h.mean.value, 2.0);
  EXPECT_DOUBLE_EQ(h.mean.error, 1 / std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(h.chi2, 8.0);
  EXPECT_EQ(h.dof, 1);
  EXPECT_DOUBLE_EQ(h.tau, std::sqrt(7.0));
  // Scatter below the errors: tau = 0.
  EXPECT_EQ(heterogeneity({1.0, 2.0, 3.0}, {1.0, 1.0, 1.0}).tau, 0.0);
  // Unequal errors: w = {1, 4}, mean (0 + 4*3)/5 = 2.4, chi2 = 2.4^2 + 4*0.6^2 = 7.2,
  // S1 - S2/S1 = 5 - 17/5 = 1.6, tau^2 = 6.2/1.6.
  const Heterogeneity u = heterogeneity({0.0, 3.0}, {1.0, 0.5});
  EXPECT_NEAR(u.mean.value, 2.4, 1e-14);
  EXPECT_NEAR(u.chi2, 7.2, 1e-13);
  EXPECT_NEAR(u.tau, std::sqrt(6.2 / 1.6), 1e-13);
}

// The point of the measure: tau estimates the true scatter of the exponents, whatever the noise. With
// fixed true values t_k and equal errors sigma, E[tau^2] = sum (t_k - mean t)^2/(K - 1) before the
// truncation at 0; with a scatter of 5 sigma the truncation almost never happens. The mean of tau^2 over
// many trials must match that at sigma and at sigma/4 (more data), within 4 standard errors.
TEST(ExponentConstancy, TheSpreadEstimatesTheTrueScatterAtAnyNoiseLevel) {
  const std::vector<double> t{0.5, 0.7, 0.9, 0.8, 0.6, 0.4};
  double tm = 0;
  for (double v : t) tm += v / t.size();
  double expected = 0;
  for (double v : t) expected += (v - tm) * (v - tm) / (t.size() - 1);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (double sigma : {0.03, 0.0075}) {
    const int trials = 4000;
    double sum = 0, sum2 = 0;
    for (int n = 0; n < trials; ++n) {
      std::vector<double> v, s(t.size(), sigma);
      for (double x : t) v.push_back(x + sigma * gauss(rng));
      const double tau2 = std::pow(heterogeneity(v, s).tau, 2);
      sum += tau2;
      sum2 += tau2 * tau2;
    }
    const double mean = sum / trials, se = std::sqrt((sum2 / trials - mean * mean) / trials);
    EXPECT_NEAR(mean, expected, 4 * se) << "sigma = " << sigma;
  }
}

// With a constant exponent, tau = 0 exactly when chi2 <= K - 1: probability P(chi2_5 <= 5) = 0.584.
TEST(ExponentConstancy, AConstantExponentGivesNoSpreadAsOftenAsChiSquaredSays) {
  std::mt19937_64 rng(11);
  const int trials = 1500;
  int zero = 0;
  for (int n = 0; n < trials; ++n) {
    const ExponentConstancy c = exponent_constancy(profile(0.5, 0.0, 0.05, &rng), kL);
    ASSERT_EQ(c.used, 6);
    zero += c.spread == 0.0;
  }
  const double p = gsl_cdf_chisq_P(5.0, 5.0), frac = static_cast<double>(zero) / trials;
  EXPECT_NEAR(frac, p, 4 * std::sqrt(p * (1 - p) / trials));
}

TEST(ExponentConstancy, SegmentsWithoutResolvedPointsAreLeftOut) {
  LocalExponent l = profile(0.5, 0.0, 0.01);
  for (std::size_t i = 0; i < l.x.size(); ++i)
    if (l.x[i] < 40) l.resolved[i] = false;  // the first two segments ([20, 28.9), [28.9, 41.6)) keep <= 1
  const ExponentConstancy c = exponent_constancy(l, kL);
  EXPECT_TRUE(std::isnan(c.segments[0].r.value));
  EXPECT_EQ(c.segments[0].points, 0);
  EXPECT_TRUE(std::isnan(c.segments[1].r.value));
  EXPECT_EQ(c.used, 4);
  EXPECT_EQ(c.dof, 3);
  EXPECT_NEAR(c.mean.value, 0.5, 1e-10);
  for (std::size_t i = 0; i < l.x.size(); ++i) l.resolved[i] = l.x[i] < 25;  // one segment left
  const ExponentConstancy none = exponent_constancy(l, kL);
  EXPECT_EQ(none.used, 1);
  EXPECT_FALSE(none.ok());
  EXPECT_TRUE(std::isnan(none.relative_spread));
}

TEST(ExponentConstancy, BadOptionsThrow) {
  const LocalExponent l = profile(0.5, 0.0, 0.01);
  EXPECT_THROW(exponent_constancy(l, 0.0), std::invalid_argument);
  EXPECT_THROW(exponent_constancy(l, kL, {0.0, 0.9, 6, 4}), std::invalid_argument);
  EXPECT_THROW(exponent_constancy(l, kL, {0.5, 0.4, 6, 4}), std::invalid_argument);
  EXPECT_THROW(exponent_constancy(l, kL, {0.1, 1.1, 6, 4}), std::invalid_argument);
  EXPECT_THROW(exponent_constancy(l, kL, {0.1, 0.9, 1, 4}), std::invalid_argument);
  EXPECT_THROW(exponent_constancy(l, kL, {0.1, 0.9, 6, 2}), std::invalid_argument);
  LocalExponent short_err = l;
  short_err.logit_err.pop_back();
  EXPECT_THROW(exponent_constancy(short_err, kL), std::invalid_argument);
  EXPECT_THROW(heterogeneity({1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(heterogeneity({1.0, 2.0}, {1.0, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace silofill::compare
