#include "silofill/compare/trend_fit.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace silofill::compare {

double TrendFits::p_value(const FitResult& f) {
  return f.dof > 0 ? gsl_cdf_chisq_Q(f.chi2, f.dof) : std::numeric_limits<double>::quiet_NaN();
}

TrendFits fit_trend(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma) {
  if (x.size() != y.size() || x.size() != sigma.size())
    throw std::invalid_argument("fit_trend: x, y and sigma differ in length");
  std::vector<std::size_t> use;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(sigma[i]) && sigma[i] > 0) use.push_back(i);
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
  t.table = select_model({candidate("constant", t.constant), candidate("proportional", t.proportional),
                          candidate("line", t.line)});
  return t;
}

}  // namespace silofill::compare
