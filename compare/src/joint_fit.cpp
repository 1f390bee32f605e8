#include "silofill/compare/joint_fit.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace silofill::compare {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Clock = std::chrono::steady_clock;

// Which column and which observable each fitted point is.
enum class Observable { R, theta, J };
struct Point {
  Observable what;
  std::size_t column;
};

bool usable(double y, double s) { return std::isfinite(y) && std::isfinite(s) && s > 0; }

std::vector<Point> fitted_points(const JointFitData& d, double lo, double hi, int stride) {
  std::vector<Point> pts;
  const std::size_t n = d.x.size();
  for (std::size_t b = 0; b < n; ++b)
    if (d.x[b] >= lo && d.x[b] <= hi && usable(d.R[b], d.R_err[b])) pts.push_back({Observable::R, b});
  std::size_t first = n;
  for (std::size_t b = 0; b < n && first == n; ++b)
    if (d.x[b] >= lo) first = b;
  for (std::size_t b = first; b < n && d.x[b] <= hi; b += static_cast<std::size_t>(stride))
    if (usable(d.theta[b], d.theta_err[b])) pts.push_back({Observable::theta, b});
  for (std::size_t b = 0; b < n; ++b)
    if (d.x[b] >= lo && d.x[b] <= hi && usable(d.J[b], d.J_err[b])) pts.push_back({Observable::J, b});
  return pts;
}

double value_of(const Point& p, const std::vector<double>& R, const std::vector<double>& theta,
                const std::vector<double>& J) {
  switch (p.what) {
    case Observable::R: return R[p.column];
    case Observable::theta: return theta[p.column];
    case Observable::J: return J[p.column];
  }
  return kNaN;
}

std::vector<std::string> names_of(VelocityForm form) {
  if (form == VelocityForm::constant) return {"theta_rep", "gamma", "v0", "q"};
  return {"theta_rep", "gamma", "v0", "q", "lambda"};
}

JointParams params_of(VelocityForm form, const Eigen::VectorXd& p) {
  JointParams j{p(0), p(1), p(2), 0.0, p(3)};
  if (form != VelocityForm::constant) j.lambda = p(4);
  return j;
}

// The model at the fitted points, and the full profiles of the last evaluation (the Jacobian's base point
// and the best fit are evaluated once).
class Model {
 public:
  Model(const JointFitData& d, const std::vector<Point>& pts, VelocityForm form, int cells)
      : d_(d), pts_(pts), form_(form), cells_(cells) {}

  Eigen::VectorXd at(const Eigen::VectorXd& p) {
    if (has_last_ && p == last_p_) return last_m_;
    ++solves;
    JointModelProfiles prof = joint_model(form_, params_of(form_, p), d_.L, d_.Q, d_.x, cells_);
    Eigen::VectorXd m(static_cast<Eigen::Index>(pts_.size()));
    for (std::size_t i = 0; i < pts_.size(); ++i) {
      m(static_cast<Eigen::Index>(i)) = value_of(pts_[i], prof.R, prof.theta, prof.J);
      if (!std::isfinite(m(static_cast<Eigen::Index>(i))))
        throw OutsideModelDomain(fmt::format("the model has no value at x = {}", d_.x[pts_[i].column]));
    }
    last_p_ = p;
    last_m_ = m;
    last_profiles = std::move(prof);
    has_last_ = true;
    return m;
  }

  // Forward differences with step `rel` |p_j| (at least `rel` times the start's magnitude).
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& p, double rel, const Eigen::VectorXd& scale) {
    const Eigen::VectorXd base = at(p);
    const JointModelProfiles keep = last_profiles;
    Eigen::MatrixXd J(base.size(), p.size());
    for (Eigen::Index j = 0; j < p.size(); ++j) {
      Eigen::VectorXd q = p;
      const double h = rel * std::max(std::abs(p(j)), scale(j));
      q(j) += h;
      Eigen::VectorXd mq;
      try {
        mq = at(q);
      } catch (const OutsideModelDomain&) {  // at a domain edge: the backward difference
        q(j) = p(j) - h;
        mq = -at(q);
        mq += 2 * base;
      }
      J.col(j) = (mq - base) / h;
    }
    at(p);  // the base point stays the last evaluation
    last_profiles = keep;
    return J;
  }

  int solves = 0;
  JointModelProfiles last_profiles;

 private:
  const JointFitData& d_;
  const std::vector<Point>& pts_;
  VelocityForm form_;
  int cells_;
  bool has_last_ = false;
  Eigen::VectorXd last_p_, last_m_;
};

// The members' covariance of the fitted points' ensemble means (empty with fewer than 3 members).
Eigen::MatrixXd members_covariance(const JointFitData& d, const std::vector<Point>& pts) {
  const std::size_t nm = d.R_members.size();
  if (nm < 3 || d.theta_members.size() != nm || d.J_members.size() != nm) return {};
  const auto k = static_cast<Eigen::Index>(pts.size());
  Eigen::MatrixXd D(static_cast<Eigen::Index>(nm), k);
  for (std::size_t m = 0; m < nm; ++m)
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double v = value_of(pts[i], d.R_members[m], d.theta_members[m], d.J_members[m]);
      if (!std::isfinite(v)) return {};  // a member without that point: no covariance from members
      D(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(i)) = v;
    }
  const Eigen::RowVectorXd mean = D.colwise().mean();
  const Eigen::MatrixXd C = D.rowwise() - mean;
  return (C.transpose() * C) / (static_cast<double>(nm) * static_cast<double>(nm - 1));
}

Eigen::MatrixXd correlation_of(const Eigen::MatrixXd& c) {
  Eigen::MatrixXd r = c;
  for (Eigen::Index i = 0; i < c.rows(); ++i)
    for (Eigen::Index j = 0; j < c.cols(); ++j) r(i, j) = c(i, j) / std::sqrt(c(i, i) * c(j, j));
  return r;
}

void fill_pulls(const JointFitData& d, const std::vector<Point>& pts, const Eigen::VectorXd& y,
                const Eigen::VectorXd& s, JointFormFit& f) {
  const std::size_t n = d.x.size();
  f.pull_R.assign(n, kNaN);
  f.pull_theta.assign(n, kNaN);
  f.pull_J.assign(n, kNaN);
  for (std::size_t b = 0; b < n; ++b) {
    if (usable(d.R[b], d.R_err[b])) f.pull_R[b] = (d.R[b] - f.model.R[b]) / d.R_err[b];
    if (usable(d.theta[b], d.theta_err[b])) f.pull_theta[b] = (d.theta[b] - f.model.theta[b]) / d.theta_err[b];
    if (usable(d.J[b], d.J_err[b])) f.pull_J[b] = (d.J[b] - f.model.J[b]) / d.J_err[b];
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const double m = value_of(pts[i], f.model.R, f.model.theta, f.model.J);
    const double c = ((y(k) - m) / s(k)) * ((y(k) - m) / s(k));
    (pts[i].what == Observable::R ? f.chi2_R : pts[i].what == Observable::theta ? f.chi2_theta : f.chi2_J) += c;
  }
}

Eigen::VectorXd start_vector(VelocityForm form, const JointParams& s) {
  Eigen::VectorXd p(form == VelocityForm::constant ? 4 : 5);
  p(0) = s.theta_rep;
  p(1) = s.gamma;
  p(2) = s.v0;
  p(3) = s.q;
  if (form != VelocityForm::constant) p(4) = s.lambda;
  return p;
}

JointFormFit fit_form(const JointFitData& d, const std::vector<Point>& pts, const Eigen::VectorXd& y,
                      const Eigen::VectorXd& s, VelocityForm form, const JointParams& start,
                      const JointFitOptions& o) {
  const auto t0 = Clock::now();
  JointFormFit f;
  f.form = form;
  Model model(d, pts, form, o.cells_per_column);
  // The minus form's turning point: with lambda > 0 it has no solution below x*, which a start taken from the
  // other forms can put inside the window; lambda = 0 (the constant form) has a solution everywhere.
  JointParams from = start;
  if (form == VelocityForm::minus) from.lambda = 0.0;
  const Eigen::VectorXd p0 = start_vector(form, from);
  // The difference steps' floor: the start's magnitude (lambda may start at 0; its scale is gamma c ~ v0).
  Eigen::VectorXd scale = p0.cwiseAbs();
  if (form != VelocityForm::constant) scale(4) = std::max(std::abs(p0(4)), 0.1 * start.v0);
  NonlinearProblem pb;
  pb.y = y;
  pb.sigma = s;
  pb.start = p0;
  pb.names = names_of(form);
  pb.model = [&](const Eigen::VectorXd& p) { return model.at(p); };
  pb.jacobian = [&](const Eigen::VectorXd& p) { return model.jacobian(p, o.jacobian_step, scale); };
  FitOptions fo;
  fo.max_iterations = o.max_iterations;
  fo.xtol = 1e-8;
  fo.gtol = 1e-8;
  try {
    f.fit = fit_nonlinear(pb, fo);
    f.ok = true;
  } catch (const std::exception& e) {
    f.note = e.what();
    f.solves = model.solves;
    f.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return f;
  }
  const Eigen::VectorXd& p = f.fit.parameters;
  f.best = params_of(form, p);
  const Eigen::MatrixXd Jm = model.jacobian(p, o.jacobian_step, scale);
  f.model = model.last_profiles;
  const Eigen::VectorXd w = s.cwiseInverse().cwiseAbs2();
  const Eigen::MatrixXd A = Jm.transpose() * w.asDiagonal() * Jm;
  const Eigen::MatrixXd Ainv = A.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::MatrixXd S = members_covariance(d, pts);
  if (S.size() > 0) {
    const Eigen::MatrixXd B = Jm.transpose() * w.asDiagonal() * S * w.asDiagonal() * Jm;
    f.covariance = Ainv * B * Ainv;
    f.errors_from = fmt::format("members' covariance (sandwich), {} members", d.R_members.size());
  } else {
    f.covariance = Ainv;
    f.errors_from = "Jacobian, (J^T W J)^-1";
  }
  f.correlation = correlation_of(f.covariance);
  fill_pulls(d, pts, y, s, f);
  f.solves = model.solves;
  f.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!f.fit.ok()) f.note = f.fit.message;
  return f;
}

}  // namespace

Measurement JointFormFit::parameter(std::string_view name) const {
  for (std::size_t i = 0; i < fit.names.size(); ++i)
    if (fit.names[i] == name) {
      const auto k = static_cast<Eigen::Index>(i);
      return {fit.parameters(k), covariance.size() ? std::sqrt(covariance(k, k)) : kNaN};
    }
  return {name == "lambda" ? 0.0 : kNaN, kNaN};
}

JointFit fit_joint(const JointFitData& d, const JointParams& start, const JointFitOptions& o) {
  const std::size_t n = d.x.size();
  for (const auto* v : {&d.R, &d.R_err, &d.theta, &d.theta_err, &d.J, &d.J_err})
    if (v->size() != n) throw std::invalid_argument("fit_joint: profiles of mismatched length");
  if (!(d.L > 0 && d.Q > 0)) throw std::invalid_argument("fit_joint: L and Q must be positive");
  if (o.theta_stride < 1 || o.cells_per_column < 1)
    throw std::invalid_argument("fit_joint: theta_stride and cells_per_column must be at least 1");
  const auto t0 = Clock::now();
  JointFit out;
  out.Q = d.Q;
  out.x_lo = o.lo * d.L;
  out.x_hi = o.hi * d.L;
  const std::vector<Point> pts = fitted_points(d, out.x_lo, out.x_hi, o.theta_stride);
  Eigen::VectorXd y(static_cast<Eigen::Index>(pts.size())), s(y.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    y(k) = value_of(pts[i], d.R, d.theta, d.J);
    s(k) = value_of(pts[i], d.R_err, d.theta_err, d.J_err);
    (pts[i].what == Observable::R ? out.points_R : pts[i].what == Observable::theta ? out.points_theta
                                                                                     : out.points_J)++;
  }
  if (out.points_R < 3 || out.points_theta < 3 || out.points_J < 3)
    throw std::invalid_argument(fmt::format(
        "fit_joint: the window [{:.4g}, {:.4g}] holds {} R, {} theta and {} J points (at least 3 each)",
        out.x_lo, out.x_hi, out.points_R, out.points_theta, out.points_J));
  std::vector<ModelCandidate> candidates;
  for (VelocityForm form : o.forms) {
    out.forms.push_back(fit_form(d, pts, y, s, form, start, o));
    const JointFormFit& f = out.forms.back();
    out.solves += f.solves;
    ModelCandidate c;
    if (f.ok) c = candidate(std::string(to_string(form)), f.fit);
    else {
      c.name = std::string(to_string(form));
      c.k = static_cast<int>(names_of(form).size());
      c.dof = static_cast<int>(pts.size()) - c.k;
      c.valid = false;
      c.note = f.note;
    }
    candidates.push_back(c);
  }
  out.selection = select_model(candidates);
  out.best = out.selection.best;
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace silofill::compare
