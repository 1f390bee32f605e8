#include "silofill/compare/exchange_law_fit.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace silofill::compare {
namespace {

constexpr const char* kWho = "fit_exchange_law";

// The thinned window's indices, with R and its error checked there.
std::vector<std::size_t> thinned_window(const std::vector<double>& x, const std::vector<double>& theta,
                                        const std::vector<double>& sigma_theta, const std::vector<double>& R,
                                        const std::vector<double>& sigma_R, double x_lo, double x_hi,
                                        int stride) {
  if (R.size() != x.size() || sigma_R.size() != x.size())
    throw std::invalid_argument(fmt::format("{}: x, R and sigma_R differ in length ({}, {}, {})", kWho,
                                            x.size(), R.size(), sigma_R.size()));
  const std::vector<int> all = profile_window(kWho, x, theta, sigma_theta, x_lo, x_hi, 1, true);
  std::vector<std::size_t> idx;
  for (std::size_t k = 0; k < all.size(); k += static_cast<std::size_t>(stride)) {
    const auto i = static_cast<std::size_t>(all[k]);
    if (!std::isfinite(R[i]) || !(R[i] > 0.0))
      throw std::invalid_argument(
          fmt::format("{}: R[{}] = {} at x = {} is not positive: no rolling grains there, so no exchange law",
                      kWho, i, R[i], x[i]));
    if (!std::isfinite(sigma_R[i]) || sigma_R[i] < 0.0)
      throw std::invalid_argument(
          fmt::format("{}: sigma_R[{}] = {} is not a standard error", kWho, i, sigma_R[i]));
    idx.push_back(i);
  }
  if (idx.size() < 3)
    throw std::invalid_argument(
        fmt::format("{}: {} independent points (every {}th of [{}, {}]), at least 3 needed", kWho, idx.size(),
                    stride, x_lo, x_hi));
  return idx;
}

FitResult fit_once(const std::vector<std::size_t>& idx, const std::vector<double>& theta,
                   const std::vector<double>& sigma_theta, const std::vector<double>& R,
                   const std::vector<double>& sigma_R, double K) {
  const auto n = static_cast<Eigen::Index>(idx.size());
  Eigen::MatrixXd X(n, 2);
  Eigen::VectorXd y(n), s(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::size_t i = idx[static_cast<std::size_t>(k)];
    X(k, 0) = 1.0;
    X(k, 1) = -1.0 / R[i];
    y(k) = theta[i];
    s(k) = std::hypot(sigma_theta[i], K * sigma_R[i] / (R[i] * R[i]));
  }
  return fit_linear_model(X, y, s, {"theta_rep", "K"});
}

}  // namespace

ExchangeLawFit fit_exchange_law(const std::vector<double>& x, const std::vector<double>& theta,
                                const std::vector<double>& sigma_theta, const std::vector<double>& R,
                                const std::vector<double>& sigma_R, double u, double x_lo, double x_hi,
                                int stride) {
  if (!(u > 0.0) || !std::isfinite(u))
    throw std::invalid_argument(fmt::format("{}: the uptake u = {} is not positive", kWho, u));
  if (stride < 1) throw std::invalid_argument(fmt::format("{}: stride {} < 1", kWho, stride));
  // No errors given: unit weights, R taken as exact, errors from the scatter (as fit_linear does).
  const bool scatter = sigma_theta.empty() && sigma_R.empty();
  const std::vector<double> unit(scatter ? x.size() : 0, 1.0), exact(scatter ? x.size() : 0, 0.0);
  const std::vector<double>&st = scatter ? unit : sigma_theta, &sR = scatter ? exact : sigma_R;
  const std::vector<std::size_t> idx = thinned_window(x, theta, st, R, sR, x_lo, x_hi, stride);
  const FitResult first = fit_once(idx, theta, st, R, sR, 0.0);
  ExchangeLawFit out;
  out.fit = fit_once(idx, theta, st, R, sR, std::abs(first.parameters(1)));
  out.errors_from_scatter = scatter;
  out.theta_rep = {out.fit.parameters(0), scatter ? out.fit.error_scaled(0) : out.fit.error(0)};
  out.K = {out.fit.parameters(1), scatter ? out.fit.error_scaled(1) : out.fit.error(1)};
  const double K = out.K.value;
  out.gamma = K > 0.0 ? Measurement{u / K, u * out.K.error / (K * K)}
                      : Measurement{std::nan(""), std::nan("")};  // no deficit: no finite rate
  out.x_lo = x_lo;
  out.x_hi = x_hi;
  return out;
}

}  // namespace silofill::compare
