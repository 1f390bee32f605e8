#include "silofill/compare/linear_fit.hpp"

#include <stdexcept>

namespace silofill::compare {

LinearFit fit_linear(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& sigma) {
  const Eigen::Index n = X.rows(), p = X.cols();
  if (y.size() != n) throw std::invalid_argument("fit_linear: X and y differ in length");
  if (sigma.size() != 0 && sigma.size() != n)
    throw std::invalid_argument("fit_linear: sigma has the wrong length");
  if (n < p) throw std::invalid_argument("fit_linear: fewer data points than parameters");
  const bool weighted = sigma.size() != 0;
  if (weighted && !(sigma.array() > 0.0).all())
    throw std::invalid_argument("fit_linear: sigma must be positive");

  const Eigen::VectorXd w = weighted ? Eigen::VectorXd(sigma.cwiseInverse()) : Eigen::VectorXd::Ones(n);
  const Eigen::MatrixXd A = w.asDiagonal() * X;
  const Eigen::VectorXd b = w.asDiagonal() * y;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < p) throw std::invalid_argument("fit_linear: the design matrix is rank deficient");

  LinearFit fit;
  fit.rank = static_cast<int>(qr.rank());
  fit.parameters = qr.solve(b);
  fit.chi2 = (A * fit.parameters - b).squaredNorm();
  fit.degrees_of_freedom = static_cast<int>(n - p);
  // (A^T A)^-1 = P R^-1 R^-T P^T from the QR factors, without forming the normal equations.
  const Eigen::MatrixXd R = qr.matrixR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd Rinv = R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd P = qr.colsPermutation();
  fit.covariance = P * (Rinv * Rinv.transpose()) * P.transpose();
  if (!weighted && fit.degrees_of_freedom > 0) fit.covariance *= fit.chi2 / fit.degrees_of_freedom;
  return fit;
}

namespace {

Eigen::VectorXd to_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<double>& sigma) {
  Eigen::MatrixXd X(static_cast<Eigen::Index>(x.size()), 2);
  X.col(0).setOnes();
  X.col(1) = to_vector(x);
  return fit_linear(X, to_vector(y), to_vector(sigma));
}

LinearFit fit_proportional(const std::vector<double>& x, const std::vector<double>& y,
                           const std::vector<double>& sigma) {
  const Eigen::MatrixXd X = to_vector(x);
  return fit_linear(X, to_vector(y), to_vector(sigma));
}

}  // namespace silofill::compare
