// The bootstrap over ensemble members (Efron & Tibshirani, "An Introduction to the Bootstrap", ch. 6 and
// 13): B resamples of n member indices drawn with replacement, an estimator applied to each, and per
// estimate the standard error (the standard deviation of the B values, divisor B - 1) and the percentile
// interval.
//
// Reproducible: resample b's i-th index is a pure function of (seed, b, i) (a counter-based generator: the
// SplitMix64 finaliser of the counter, unbiased by rejection), so the result does not depend on the order in
// which resamples are evaluated and bootstrap_resample(n, seed, b) recreates any one of them.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace silofill::compare {

// From a list of member indices (with repetitions) to a vector of estimates, the same length every call.
// Return NaN for an estimate that the resample does not define (it is counted, not used); exceptions
// propagate.
using MemberEstimator = std::function<std::vector<double>(const std::vector<int>& members)>;

struct BootstrapOptions {
  int resamples = 1000;
  std::uint64_t seed = 1;
  double confidence = 0.6827;  // percentile interval [q((1-c)/2), q((1+c)/2)]; 0.6827: +-1 sigma if normal
};

struct BootstrapEstimate {
  double estimate = 0.0;            // the estimator on all members 0..n-1 (the point estimate)
  double mean = 0.0;                // mean over the finite resample values
  double standard_error = 0.0;      // their standard deviation (divisor count - 1)
  double lower = 0.0, upper = 0.0;  // percentile interval (linear interpolation between order statistics)
  double bias() const { return mean - estimate; }
  int undefined = 0;  // resamples where the estimate was not finite
  // Distinct multisets of members among the resamples where it was finite. Below 2 (two members, and an
  // estimate that needs both) the values differ by round-off only: standard_error, lower and upper are NaN.
  int distinct = 0;
};

struct BootstrapResult {
  std::vector<BootstrapEstimate> estimates;
  int members = 0, resamples = 0;
  std::uint64_t seed = 0;
  double confidence = 0.0;
};

// Throws std::invalid_argument for members < 1, resamples < 2, confidence outside (0, 1), an empty
// estimator, or one whose output length changes.
BootstrapResult bootstrap(int members, const MemberEstimator& estimator,
                          const BootstrapOptions& options = {});

// Resample b (0-based) of the bootstrap with this seed: n indices in [0, n).
std::vector<int> bootstrap_resample(int members, std::uint64_t seed, int resample);

}  // namespace silofill::compare
