#include "silofill/compare/curve_root.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>

namespace silofill::compare {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The points sorted by x, with the interpolants of y (Steffen) and of its error (linear).
class Curve {
 public:
  Curve(std::vector<double> x, std::vector<double> y, std::vector<double> e) {
    if (x.size() != y.size() || x.size() != e.size()) throw std::invalid_argument("curve: sizes differ");
    if (x.size() < 2) throw std::invalid_argument("curve: at least 2 points are needed");
    std::vector<std::size_t> order(x.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
    for (std::size_t i : order) {
      x_.push_back(x[i]);
      y_.push_back(y[i]);
      e_.push_back(e[i]);
    }
    for (std::size_t i = 1; i < x_.size(); ++i)
      if (!(x_[i] > x_[i - 1])) throw std::invalid_argument("curve: the x values must be distinct");
    const gsl_interp_type* type = x_.size() >= 3 ? gsl_interp_steffen : gsl_interp_linear;
    y_interp_.reset(gsl_interp_alloc(type, x_.size()));
    e_interp_.reset(gsl_interp_alloc(gsl_interp_linear, x_.size()));
    gsl_interp_init(y_interp_.get(), x_.data(), y_.data(), x_.size());
    gsl_interp_init(e_interp_.get(), x_.data(), e_.data(), x_.size());
  }
  double y(double x) const {
    return gsl_interp_eval(y_interp_.get(), x_.data(), y_.data(), clamp(x), nullptr);
  }
  double dy(double x) const {
    return gsl_interp_eval_deriv(y_interp_.get(), x_.data(), y_.data(), clamp(x), nullptr);
  }
  double err(double x) const {
    return gsl_interp_eval(e_interp_.get(), x_.data(), e_.data(), clamp(x), nullptr);
  }
  bool inside(double x) const { return x >= x_.front() && x <= x_.back(); }
  const std::vector<double>& xs() const { return x_; }
  const std::vector<double>& ys() const { return y_; }

 private:
  double clamp(double x) const { return std::clamp(x, x_.front(), x_.back()); }
  struct Free {
    void operator()(gsl_interp* p) const { gsl_interp_free(p); }
  };
  std::vector<double> x_, y_, e_;
  std::unique_ptr<gsl_interp, Free> y_interp_, e_interp_;
};

struct Target {
  const Curve* curve;
  double value;
};

double residual(double x, void* p) {
  const auto* t = static_cast<const Target*>(p);
  return t->curve->y(x) - t->value;
}

// Brent's method on [lo, hi], where the residual changes sign.
double brent(const Curve& curve, double target, double lo, double hi) {
  Target t{&curve, target};
  gsl_function f{&residual, &t};
  std::unique_ptr<gsl_root_fsolver, void (*)(gsl_root_fsolver*)> solver(
      gsl_root_fsolver_alloc(gsl_root_fsolver_brent), gsl_root_fsolver_free);
  gsl_root_fsolver_set(solver.get(), &f, lo, hi);
  double root = 0.5 * (lo + hi);
  for (int iter = 0; iter < 200; ++iter) {
    gsl_root_fsolver_iterate(solver.get());
    root = gsl_root_fsolver_root(solver.get());
    const double a = gsl_root_fsolver_x_lower(solver.get()), b = gsl_root_fsolver_x_upper(solver.get());
    if (gsl_root_test_interval(a, b, 0.0, 1e-12) == GSL_SUCCESS) break;
  }
  return root;
}

}  // namespace

CurveRoot curve_root(std::vector<double> x, std::vector<double> y, std::vector<double> y_err, double target,
                     double target_err) {
  const Curve curve(std::move(x), std::move(y), std::move(y_err));
  const std::vector<double>& xs = curve.xs();
  const std::vector<double>& ys = curve.ys();
  CurveRoot out;
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    const double a = ys[i] - target, b = ys[i + 1] - target;
    if (a == 0.0 || a * b < 0.0 || (b == 0.0 && i + 2 == xs.size())) {
      out.x = a == 0.0 ? xs[i] : (b == 0.0 ? xs[i + 1] : brent(curve, target, xs[i], xs[i + 1]));
      out.slope = curve.dy(out.x);
      const double e = std::hypot(curve.err(out.x), target_err);
      out.x_err = out.slope != 0.0 ? e / std::abs(out.slope) : std::numeric_limits<double>::infinity();
      out.found = true;
      return out;
    }
  }
  const auto [lo, hi] = std::minmax_element(ys.begin(), ys.end());
  out.why = "the measured curve (" + std::to_string(*lo) + " to " + std::to_string(*hi) +
            ") does not reach " + std::to_string(target) + " between x = " + std::to_string(xs.front()) +
            " and " + std::to_string(xs.back());
  out.x = out.x_err = kNaN;
  return out;
}

CurveValue curve_value(std::vector<double> x, std::vector<double> y, std::vector<double> y_err, double at) {
  const Curve curve(std::move(x), std::move(y), std::move(y_err));
  if (!curve.inside(at)) return {kNaN, kNaN};
  return {curve.y(at), curve.err(at)};
}

}  // namespace silofill::compare
