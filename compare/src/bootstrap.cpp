#include "silofill/compare/bootstrap.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

namespace silofill::compare {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A 64-bit hash of (seed, resample, index, attempt): each key word passes through the finaliser in turn.
std::uint64_t counter_hash(std::uint64_t seed, std::uint64_t resample, std::uint64_t index,
                           std::uint64_t attempt) {
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ resample);
  h = splitmix64(h ^ index);
  return splitmix64(h ^ attempt);
}

// Uniform in [0, n) without modulo bias: reject the top 2^64 mod n values and draw again with the next
// attempt.
int draw(std::uint64_t seed, std::uint64_t resample, std::uint64_t index, std::uint64_t n) {
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                              std::numeric_limits<std::uint64_t>::max() % n;  // multiple of n
  for (std::uint64_t attempt = 0;; ++attempt) {
    const std::uint64_t h = counter_hash(seed, resample, index, attempt);
    if (h < limit) return static_cast<int>(h % n);
  }
}

// Linear interpolation between order statistics (Hyndman-Fan type 7) of sorted values.
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double t = pos - static_cast<double>(lo);
  return sorted[lo] + t * (sorted[hi] - sorted[lo]);
}

}  // namespace

std::vector<int> bootstrap_resample(int members, std::uint64_t seed, int resample) {
  if (members < 1) throw std::invalid_argument("bootstrap_resample: members < 1");
  if (resample < 0) throw std::invalid_argument("bootstrap_resample: resample < 0");
  std::vector<int> idx(static_cast<std::size_t>(members));
  for (int i = 0; i < members; ++i)
    idx[static_cast<std::size_t>(i)] =
        draw(seed, static_cast<std::uint64_t>(resample), static_cast<std::uint64_t>(i),
             static_cast<std::uint64_t>(members));
  return idx;
}

BootstrapResult bootstrap(int members, const MemberEstimator& estimator, const BootstrapOptions& options) {
  if (members < 1) throw std::invalid_argument("bootstrap: members < 1");
  if (options.resamples < 2) throw std::invalid_argument("bootstrap: fewer than 2 resamples");
  if (!(options.confidence > 0.0 && options.confidence < 1.0))
    throw std::invalid_argument("bootstrap: confidence must lie in (0, 1)");
  if (!estimator) throw std::invalid_argument("bootstrap: no estimator");

  std::vector<int> all(static_cast<std::size_t>(members));
  for (int i = 0; i < members; ++i) all[static_cast<std::size_t>(i)] = i;
  const std::vector<double> point = estimator(all);
  const std::size_t m = point.size();

  std::vector<std::vector<double>> values(m);
  std::vector<std::set<std::vector<int>>> distinct(m);  // the member multisets each estimate is defined on
  BootstrapResult out;
  out.estimates.resize(m);
  for (std::size_t e = 0; e < m; ++e) out.estimates[e].estimate = point[e];
  for (int b = 0; b < options.resamples; ++b) {
    std::vector<int> resample = bootstrap_resample(members, options.seed, b);
    const std::vector<double> est = estimator(resample);
    std::sort(resample.begin(), resample.end());
    if (est.size() != m)
      throw std::invalid_argument(fmt::format(
          "bootstrap: the estimator returned {} values on resample {}, {} on all members", est.size(), b, m));
    for (std::size_t e = 0; e < m; ++e) {
      if (std::isfinite(est[e])) {
        values[e].push_back(est[e]);
        distinct[e].insert(resample);
      } else
        ++out.estimates[e].undefined;
    }
  }
  for (std::size_t e = 0; e < m; ++e) {
    std::vector<double>& v = values[e];
    BootstrapEstimate& be = out.estimates[e];
    be.distinct = static_cast<int>(distinct[e].size());
    if (v.empty()) {
      be.mean = be.standard_error = be.lower = be.upper = kNaN;
      continue;
    }
    double mean = 0.0;
    for (const double u : v) mean += u;
    mean /= static_cast<double>(v.size());
    double ss = 0.0;
    for (const double u : v) ss += (u - mean) * (u - mean);
    be.mean = mean;
    if (be.distinct < 2) {
      // Every defined value comes from the same members (two members whose estimate needs both): the
      // spread of the values is round-off, not an error. Undefined, so that callers fall back on their own.
      be.standard_error = be.lower = be.upper = kNaN;
      continue;
    }
    be.standard_error = std::sqrt(ss / static_cast<double>(v.size() - 1));
    std::sort(v.begin(), v.end());
    be.lower = quantile(v, 0.5 * (1.0 - options.confidence));
    be.upper = quantile(v, 0.5 * (1.0 + options.confidence));
  }
  out.members = members;
  out.resamples = options.resamples;
  out.seed = options.seed;
  out.confidence = options.confidence;
  return out;
}

}  // namespace silofill::compare
