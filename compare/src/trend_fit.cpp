#include "silofill/compare/trend_fit.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace silofill::compare {

TrendFits fit_trend(const std::vector<double>& x, const std::vector<double>& y,
                    const std::vector<double>& sigma) {
  if (x.size() != y.size() || x.size() != sigma.size())
    throw std::invalid_argument("fit_trend: x, y and sigma differ in length");
  std::vector<std::size_t> use;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(sigma[i]) && sigma[i] > 0)
      use.push_back(i);
  if (use.size() < 3)
    throw std::invalid_argument("fit_trend: needs at least 3 points with a value and a positive error");
  const auto n = static_cast<Eigen::Index>(use.size());
  Eigen::MatrixXd one(n, 1), prop(n, 1), line(n, 2);
  Eigen::VectorXd yv(n), sv(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::size_t i = use[static_cast<std::size_t>(k)];
    one(k, 0) = 1.0;
    prop(k, 0) = x[i];
    line(k, 0) = 1.0;
    line(k, 1) = x[i];
    yv(k) = y[i];
    sv(k) = sigma[i];
  }
  TrendFits t;
  t.points = static_cast<int>(n);
  t.constant = fit_linear_model(one, yv, sv, {"c"});
  t.proportional = fit_linear_model(prop, yv, sv, {"b"});
  t.line = fit_linear_model(line, yv, sv, {"a", "b"});
  // The power law, where it is defined.
  bool positive = true;
  for (Eigen::Index k = 0; k < n; ++k) positive = positive && prop(k, 0) > 0 && yv(k) > 0;
  ModelCandidate power{"power law", 2, 0.0, static_cast<int>(n) - 2, false, "needs every x > 0 and y > 0"};
  if (positive) {
    Eigen::MatrixXd logx(n, 2);
    Eigen::VectorXd logy(n), logs(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      logx(k, 0) = 1.0;
      logx(k, 1) = std::log(prop(k, 0));
      logy(k) = std::log(yv(k));
      logs(k) = sv(k) / yv(k);
    }
    const FitResult start = fit_linear_model(logx, logy, logs);
    NonlinearProblem pr;
    pr.y = yv;
    pr.sigma = sv;
    pr.names = {"c", "alpha"};
    pr.start = Eigen::Vector2d(std::exp(start.parameters(0)), start.parameters(1));
    const Eigen::VectorXd xs = prop.col(0);
    pr.model = [xs](const Eigen::VectorXd& p) -> Eigen::VectorXd {
      return (p(1) * xs.array().log()).exp() * p(0);
    };
    pr.jacobian = [xs](const Eigen::VectorXd& p) -> Eigen::MatrixXd {
      Eigen::MatrixXd J(xs.size(), 2);
      J.col(0) = (p(1) * xs.array().log()).exp().matrix();
      J.col(1) = (J.col(0).array() * xs.array().log() * p(0)).matrix();
      return J;
    };
    t.power = fit_nonlinear(pr);
    t.power_fitted = t.power.ok();
    power = candidate("power law", t.power);
    if (!t.power_fitted) {
      power.valid = false;
      power.note = std::string("the fit did not converge: ") + t.power.message;
    }
  }
  t.table = select_model({candidate("constant", t.constant), candidate("proportional", t.proportional),
                          candidate("line", t.line), power});
  return t;
}

}  // namespace silofill::compare
