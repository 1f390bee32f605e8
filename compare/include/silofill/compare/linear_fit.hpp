// Weighted linear least squares, the building block of every profile fit (R proportional to x, the R_t
// transform, v = v0 - a/x, ...). Solved by Eigen's column-pivoting Householder QR on the whitened system;
// the parameter covariance is (X^T W X)^-1, scaled by chi^2/dof when no errors are given.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace silofill::compare {

struct LinearFit {
  Eigen::VectorXd parameters;
  Eigen::MatrixXd covariance;
  double chi2 = 0.0;
  int degrees_of_freedom = 0;
  int rank = 0;

  double error(int i) const { return std::sqrt(covariance(i, i)); }
};

// Fits y = X beta. sigma: standard errors of y (empty: unit weights, covariance scaled by chi2/dof).
// Throws std::invalid_argument on mismatched sizes, fewer rows than columns, non-positive sigma or a
// rank-deficient design.
LinearFit fit_linear(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& sigma = {});

// y = a + b x
LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<double>& sigma = {});
// y = b x (through the origin)
LinearFit fit_proportional(const std::vector<double>& x, const std::vector<double>& y,
                           const std::vector<double>& sigma = {});

}  // namespace silofill::compare
