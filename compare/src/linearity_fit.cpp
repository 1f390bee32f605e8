#include "silofill/compare/linearity_fit.hpp"

#include <cmath>

namespace silofill::compare {

namespace {

DeviationProfile deviation(const std::vector<double>& x, const Eigen::VectorXd& y, const Eigen::VectorXd& s,
                           const Eigen::VectorXd& model) {
  DeviationProfile d;
  d.x = x;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    const double m = model(i), r = y(i) - m, pull = r / s(i);
    d.model.push_back(m);
    d.residual.push_back(r);
    d.pull.push_back(pull);
    d.relative.push_back(r / m);
    d.relative_err.push_back(s(i) / std::abs(m));
    if (std::abs(pull) > d.max_abs_pull) {
      d.max_abs_pull = std::abs(pull);
      d.max_abs_pull_x = x[static_cast<std::size_t>(i)];
    }
  }
  return d;
}

}  // namespace

LinearityFit fit_linearity(const std::vector<double>& x, const std::vector<double>& R,
                           const std::vector<double>& sigma_R, double x_lo, double x_hi) {
  const std::vector<int> idx = profile_window("fit_linearity", x, R, sigma_R, x_lo, x_hi, 2, false);
  const auto n = static_cast<Eigen::Index>(idx.size());
  Eigen::MatrixXd X(n, 2);
  Eigen::VectorXd y(n), s(n);
  std::vector<double> xw;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto j = static_cast<std::size_t>(idx[static_cast<std::size_t>(i)]);
    X(i, 0) = x[j];
    X(i, 1) = 1.0;
    y(i) = R[j];
    s(i) = sigma_R[j];
    xw.push_back(x[j]);
  }
  LinearityFit out;
  out.line = fit_linear_model(X, y, s, {"b", "c"});
  out.proportional = fit_linear_model(X.leftCols(1), y, s, {"b"});
  out.line_deviation = deviation(xw, y, s, X * out.line.parameters);
  out.proportional_deviation = deviation(xw, y, s, X.leftCols(1) * out.proportional.parameters);
  const double b = out.line.parameters(0), c = out.line.parameters(1);
  // d(c/b)/db = -c/b^2, d(c/b)/dc = 1/b
  const double db = -c / (b * b), dc = 1.0 / b;
  const Eigen::MatrixXd& C = out.line.covariance;
  out.offset = {c / b, std::sqrt(db * db * C(0, 0) + dc * dc * C(1, 1) + 2.0 * db * dc * C(0, 1))};
  return out;
}

}  // namespace silofill::compare
