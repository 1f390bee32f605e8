#include "silofill/compare/bootstrap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

namespace silofill::compare {
namespace {

std::vector<double> normal_members(int n, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<double> v(static_cast<std::size_t>(n));
  for (double& x : v) x = g(rng);
  return v;
}

MemberEstimator mean_of(const std::vector<double>& data) {
  return [&data](const std::vector<int>& idx) {
    double s = 0.0;
    for (const int i : idx) s += data[static_cast<std::size_t>(i)];
    return std::vector<double>{s / static_cast<double>(idx.size())};
  };
}

// The bootstrap standard error of a mean. With B resamples its Monte Carlo relative error is
// 1/sqrt(2(B-1)) = 1.6% (B = 2000), so it matches the exact plug-in value sqrt(sum (x - xbar)^2/n)/sqrt(n)
// within 4 x 1.6% = 6.3%; against sigma/sqrt(n) the sample's own std adds 1/sqrt(2(n-1)) = 3.5% (n = 400):
// combined 3.9%, band 4 x 3.9% = 15.5%.
TEST(Bootstrap, StandardErrorOfTheMeanMatchesSigmaOverRootN) {
  const int n = 400;
  const double sigma = 2.0;
  const std::vector<double> data = normal_members(n, sigma, 51);
  BootstrapOptions o;
  o.resamples = 2000;
  o.seed = 7;
  const BootstrapResult r = bootstrap(n, mean_of(data), o);
  ASSERT_EQ(r.estimates.size(), 1u);
  const BootstrapEstimate& e = r.estimates[0];
  double mean = 0.0, ss = 0.0;
  for (const double x : data) mean += x / n;
  for (const double x : data) ss += (x - mean) * (x - mean);
  const double plug_in = std::sqrt(ss / n) / std::sqrt(double(n));
  EXPECT_DOUBLE_EQ(e.estimate, mean);
  EXPECT_NEAR(e.standard_error / plug_in, 1.0, 0.063);
  EXPECT_NEAR(e.standard_error / (sigma / std::sqrt(double(n))), 1.0, 0.155);
  // the bootstrap mean of a mean is unbiased: |bias| within 4 Monte Carlo errors SE/sqrt(B)
  EXPECT_LT(std::abs(e.bias()), 4.0 * e.standard_error / std::sqrt(2000.0));
  // percentile interval at 68.27%: half-width = SE for a normal; each quantile's Monte Carlo error is
  // sqrt(q(1-q)/B)/phi(z_q) = 0.034 SE, band 4 x 0.034 ~ 0.14
  EXPECT_NEAR(0.5 * (e.upper - e.lower) / e.standard_error, 1.0, 0.14);
  EXPECT_EQ(e.undefined, 0);
  std::cout << "[measured] SE_boot = " << e.standard_error << ", plug-in " << plug_in << ", sigma/sqrt(n) "
            << sigma / std::sqrt(double(n)) << "; interval half-width/SE "
            << 0.5 * (e.upper - e.lower) / e.standard_error << "\n";
}

// Averaged over 200 data sets of n = 50 members (B = 200 each), the bootstrap variance of the mean has
// expectation sigma^2 (n-1)/n^2 (the plug-in variance is biased by (n-1)/n). Each SE^2 has relative std
// sqrt(2/(n-1) + 2/(B-1)) = 0.23, the average of 200 of them 0.016: band 4 x 0.016 = 6.4%.
TEST(Bootstrap, AverageBootstrapVarianceIsSigmaSquaredOverN) {
  const int n = 50, sets = 200;
  const double sigma = 1.5;
  double sum = 0.0;
  BootstrapOptions o;
  o.resamples = 200;
  for (int k = 0; k < sets; ++k) {
    const std::vector<double> data = normal_members(n, sigma, 1000 + static_cast<std::uint64_t>(k));
    o.seed = static_cast<std::uint64_t>(k);
    const double se = bootstrap(n, mean_of(data), o).estimates[0].standard_error;
    sum += se * se;
  }
  const double expect = sigma * sigma * (n - 1) / (double(n) * n);
  EXPECT_NEAR(sum / sets / expect, 1.0, 0.064);
  std::cout << "[measured] mean SE_boot^2 / (sigma^2 (n-1)/n^2) = " << sum / sets / expect << "\n";
}

// Reproducible and order-independent: the same seed gives the same result bit for bit; every resample the
// estimator saw is bootstrap_resample(n, seed, b); another seed gives other resamples.
TEST(Bootstrap, ResamplesAreAPureFunctionOfSeedAndIndex) {
  const std::vector<double> data = normal_members(50, 1.0, 52);
  std::vector<std::vector<int>> seen;
  const MemberEstimator record = [&](const std::vector<int>& idx) {
    seen.push_back(idx);
    return mean_of(data)(idx);
  };
  BootstrapOptions o;
  o.resamples = 20;
  o.seed = 99;
  const BootstrapResult a = bootstrap(50, record, o);
  ASSERT_EQ(seen.size(), 21u);  // all members first, then the 20 resamples
  for (int b = 0; b < 20; ++b)
    EXPECT_EQ(seen[static_cast<std::size_t>(b + 1)], bootstrap_resample(50, 99, b));
  const BootstrapResult again = bootstrap(50, mean_of(data), o);
  EXPECT_EQ(a.estimates[0].standard_error, again.estimates[0].standard_error);
  EXPECT_EQ(a.estimates[0].lower, again.estimates[0].lower);
  EXPECT_NE(bootstrap_resample(50, 99, 3), bootstrap_resample(50, 100, 3));
  EXPECT_NE(bootstrap_resample(50, 99, 3), bootstrap_resample(50, 99, 4));
}

// The index generator is uniform: 10^5 draws over 10 members; Pearson's chi2 with 9 dof stays below 27.9
// (p = 0.001).
TEST(Bootstrap, IndicesAreUniform) {
  std::vector<double> counts(10, 0.0);
  for (int b = 0; b < 10000; ++b)
    for (const int i : bootstrap_resample(10, 5, b)) counts[static_cast<std::size_t>(i)] += 1.0;
  double chi2 = 0.0;
  for (const double c : counts) chi2 += (c - 1e4) * (c - 1e4) / 1e4;
  EXPECT_LT(chi2, 27.9);
  std::cout << "[measured] index uniformity chi2 (9 dof) = " << chi2 << "\n";
}

// Generic: several estimates at once; an estimate the resample does not define (NaN) is counted, not used.
TEST(Bootstrap, VectorEstimatorAndUndefinedValues) {
  const std::vector<double> data = normal_members(30, 1.0, 53);
  const MemberEstimator est = [&](const std::vector<int>& idx) {
    double s = 0.0, s2 = 0.0;
    int distinct_first = 0;
    for (const int i : idx) {
      s += data[static_cast<std::size_t>(i)];
      s2 += data[static_cast<std::size_t>(i)] * data[static_cast<std::size_t>(i)];
      distinct_first += i == 0 ? 1 : 0;
    }
    const double m = s / static_cast<double>(idx.size());
    // third estimate undefined unless member 0 was drawn
    return std::vector<double>{m, s2 / static_cast<double>(idx.size()) - m * m,
                               distinct_first > 0 ? m : std::nan("")};
  };
  BootstrapOptions o;
  o.resamples = 500;
  const BootstrapResult r = bootstrap(30, est, o);
  ASSERT_EQ(r.estimates.size(), 3u);
  EXPECT_EQ(r.estimates[0].undefined, 0);
  // P(member 0 not drawn) = (29/30)^30 = 0.36: about 180 of 500 undefined, binomial std 11
  EXPECT_NEAR(r.estimates[2].undefined, 500 * std::pow(29.0 / 30.0, 30), 4 * 11);
  EXPECT_GT(r.estimates[1].standard_error, 0.0);
  EXPECT_EQ(r.members, 30);
  EXPECT_EQ(r.resamples, 500);
}

// Two members and an estimate that needs both (a spread, a fit to their scatter): the resamples that
// define it are {0, 1} and {1, 0}, the same members, whose values differ by round-off. That is no error bar;
// the bootstrap says it has none. A mean of the same two members is defined on {0, 0} and {1, 1} too.
TEST(Bootstrap, TwoMembersGiveNoErrorForAnEstimateThatNeedsBoth) {
  const std::vector<double> data{1.0, 2.0};
  const MemberEstimator spread_and_mean = [&data](const std::vector<int>& idx) {
    const double a = data[static_cast<std::size_t>(idx[0])], b = data[static_cast<std::size_t>(idx[1])];
    const double mean = (a + b) / 2.0;
    // Summed in resample order, so that {0, 1} and {1, 0} differ in the last bit as fits do.
    const double spread = idx[0] == idx[1] ? std::nan("") : std::abs(a - b) + 1e-16 * idx[0];
    return std::vector<double>{spread, mean};
  };
  const BootstrapResult r = bootstrap(2, spread_and_mean, {200, 7, 0.6827});
  const BootstrapEstimate& spread = r.estimates[0];
  EXPECT_EQ(spread.distinct, 1);
  EXPECT_GT(spread.undefined, 50);
  EXPECT_TRUE(std::isnan(spread.standard_error));
  EXPECT_TRUE(std::isnan(spread.lower));
  EXPECT_TRUE(std::isnan(spread.upper));
  EXPECT_DOUBLE_EQ(spread.estimate, 1.0);
  const BootstrapEstimate& mean = r.estimates[1];
  EXPECT_EQ(mean.distinct, 3);  // {0, 0}, {0, 1}, {1, 1}
  EXPECT_EQ(mean.undefined, 0);
  EXPECT_GT(mean.standard_error, 0.3);  // the plug-in value is 0.5 / sqrt(2) = 0.35
  EXPECT_LT(mean.standard_error, 0.4);
}

TEST(Bootstrap, OneMemberGivesNoError) {
  const std::vector<double> data{3.0};
  const BootstrapResult r = bootstrap(1, mean_of(data), {50, 1, 0.6827});
  EXPECT_EQ(r.estimates[0].distinct, 1);
  EXPECT_TRUE(std::isnan(r.estimates[0].standard_error));
  EXPECT_DOUBLE_EQ(r.estimates[0].estimate, 3.0);
}

TEST(Bootstrap, BadInputThrows) {
  const std::vector<double> data = normal_members(10, 1.0, 54);
  EXPECT_THROW(bootstrap(0, mean_of(data)), std::invalid_argument);
  BootstrapOptions o;
  o.resamples = 1;
  EXPECT_THROW(bootstrap(10, mean_of(data), o), std::invalid_argument);
  o = {};
  o.confidence = 1.0;
  EXPECT_THROW(bootstrap(10, mean_of(data), o), std::invalid_argument);
  EXPECT_THROW(bootstrap(10, MemberEstimator{}), std::invalid_argument);
  int calls = 0;
  const MemberEstimator changing = [&](const std::vector<int>&) {
    return std::vector<double>(static_cast<std::size_t>(++calls == 1 ? 1 : 2), 0.0);
  };
  EXPECT_THROW(bootstrap(10, changing), std::invalid_argument);
}

}  // namespace
}  // namespace silofill::compare
