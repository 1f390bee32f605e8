#include "silofill/compare/joint_fit.hpp"

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace silofill::compare {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Clock = std::chrono::steady_clock;

// Which column and which observable each fitted point is.
enum class Observable { R, theta, J, f, phi };
struct Point {
  Observable what;
  std::size_t column;
};

bool usable(double y, double s) { return std::isfinite(y) && std::isfinite(s) && s > 0; }

std::vector<Point> fitted_points(const JointFitData& d, double lo, double hi, int stride, bool mixture) {
  std::vector<Point> pts;
  const std::size_t n = d.x.size();
  auto every = [&](Observable what, const std::vector<double>& y, const std::vector<double>& s) {
    for (std::size_t b = 0; b < n; ++b)
      if (d.x[b] >= lo && d.x[b] <= hi && usable(y[b], s[b])) pts.push_back({what, b});
  };
  every(Observable::R, d.R, d.R_err);
  std::size_t first = n;
  for (std::size_t b = 0; b < n && first == n; ++b)
    if (d.x[b] >= lo) first = b;
  for (std::size_t b = first; b < n && d.x[b] <= hi; b += static_cast<std::size_t>(stride))
    if (usable(d.theta[b], d.theta_err[b])) pts.push_back({Observable::theta, b});
  every(Observable::J, d.J, d.J_err);
  if (mixture) {
    every(Observable::f, d.f, d.f_err);
    every(Observable::phi, d.phi_dn, d.phi_dn_err);
  }
  return pts;
}

// The five profiles a point can be read from: R, theta, J, f, phi_dn.
using Profiles = std::array<const std::vector<double>*, 5>;

double value_of(const Point& p, const Profiles& c) {
  const std::vector<double>* v = c[static_cast<std::size_t>(p.what)];
  return v && p.column < v->size() ? (*v)[p.column] : kNaN;
}

Profiles model_columns(const JointModelProfiles& m) { return {&m.R, &m.theta, &m.J, &m.f, &m.phi_dn}; }

std::vector<std::string> names_of(VelocityForm form) {
  if (form == VelocityForm::constant) return {"theta_rep", "gamma", "v0", "q"};
  return {"theta_rep", "gamma", "v0", "q", "lambda"};
}

// What one fit needs: the parameters' names, start and difference scale, and the model at a parameter
// vector.
struct Spec {
  std::vector<std::string> names;
  Eigen::VectorXd start, scale;
  std::function<JointParams(const Eigen::VectorXd&)> params;
  std::function<JointModelProfiles(const JointParams&, long step_budget)> profiles;
};

Spec one_species_spec(VelocityForm form, const JointParams& start, const JointFitData& d, int cells) {
  Spec s;
  s.names = names_of(form);
  // The minus form's turning point: with lambda > 0 it has no solution below x*, which a start taken from
  // the other forms can put inside the window; lambda = 0 (the constant form) has a solution everywhere.
  const double lambda0 = form == VelocityForm::minus ? 0.0 : start.lambda;
  s.start.resize(static_cast<Eigen::Index>(s.names.size()));
  s.start << start.theta_rep, start.gamma, start.v0, start.q;
  if (form != VelocityForm::constant) s.start(4) = lambda0;
  // The difference steps' floor: the start's magnitude (lambda may start at 0; its scale is ~ v0).
  s.scale = s.start.cwiseAbs();
  if (form != VelocityForm::constant) s.scale(4) = std::max(std::abs(lambda0), 0.1 * start.v0);
  s.params = [form](const Eigen::VectorXd& p) {
    JointParams j{p(0), p(1), p(2), 0.0, p(3)};
    if (form != VelocityForm::constant) j.lambda = p(4);
    return j;
  };
  s.profiles = [form, &d, cells](const JointParams& j, long budget) {
    return joint_model(form, j, d.L, d.Q, d.x, cells, budget);
  };
  return s;
}

Spec mixture_spec(MixtureClosure closure, const JointParams& start, const JointFitData& d, int cells) {
  Spec s;
  // lambda: the velocity correction v = v0 + lambda (theta - theta_up), which lets R(x) have the offset
  // lambda/gamma that the lattice's R shows (the conservative form of one species).
  s.names = {"theta_up", "theta_dn", "gamma", "v0", "q", "lambda"};
  s.start.resize(6);
  s.start << start.theta_up, start.theta_dn, start.gamma, start.v0, start.q, start.lambda;
  s.scale = s.start.cwiseAbs();
  s.scale(5) = std::max(std::abs(start.lambda), 0.1 * start.v0);
  s.params = [](const Eigen::VectorXd& p) {
    JointParams j;
    j.theta_up = p(0);
    j.theta_dn = p(1);
    j.gamma = p(2);
    j.v0 = p(3);
    j.q = p(4);
    j.lambda = p(5);
    return j;
  };
  s.profiles = [closure, &d, cells](const JointParams& j, long budget) {
    return joint_mixture_model(closure, j, d.L, d.Q, d.feed_up, d.x, cells, budget);
  };
  return s;
}

// The model at the fitted points, and the full profiles of the last evaluation (the Jacobian's base point
// and the best fit are evaluated once).
class Model {
 public:
  Model(const JointFitData& d, const std::vector<Point>& pts, const Spec& spec)
      : d_(d), pts_(pts), spec_(spec) {}

  Eigen::VectorXd at(const Eigen::VectorXd& p) {
    if (has_last_ && p == last_p_) return last_m_;
    const long budget = solves++ == 0 ? kJointStartStepBudget : kJointTrialStepBudget;
    JointModelProfiles prof = spec_.profiles(spec_.params(p), budget);
    const Profiles cols = model_columns(prof);
    Eigen::VectorXd m(static_cast<Eigen::Index>(pts_.size()));
    for (std::size_t i = 0; i < pts_.size(); ++i) {
      m(static_cast<Eigen::Index>(i)) = value_of(pts_[i], cols);
      if (!std::isfinite(m(static_cast<Eigen::Index>(i))))
        throw OutsideModelDomain(fmt::format("the model has no value at x = {}", d_.x[pts_[i].column]));
    }
    last_p_ = p;
    last_m_ = m;
    last_profiles = std::move(prof);
    has_last_ = true;
    return m;
  }

  // Forward differences with step `rel` max(|p_j|, scale_j).
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& p, double rel) {
    const Eigen::VectorXd base = at(p);
    const JointModelProfiles keep = last_profiles;
    Eigen::MatrixXd J(base.size(), p.size());
    for (Eigen::Index j = 0; j < p.size(); ++j) {
      Eigen::VectorXd q = p;
      const double h = rel * std::max(std::abs(p(j)), spec_.scale(j));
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
  const Spec& spec_;
  bool has_last_ = false;
  Eigen::VectorXd last_p_, last_m_;
};

// The members' covariance of the fitted points' ensemble means (empty with fewer than 3 members). A member
// without a value at a point (a column without a deposit) counts there with the other members' mean: it
// adds nothing to the spread.
Eigen::MatrixXd members_covariance(const JointFitData& d, const std::vector<Point>& pts, bool mixture) {
  const std::size_t nm = d.R_members.size();
  if (nm < 3 || d.theta_members.size() != nm || d.J_members.size() != nm) return {};
  if (mixture && (d.f_members.size() != nm || d.phi_dn_members.size() != nm)) return {};
  const auto k = static_cast<Eigen::Index>(pts.size());
  Eigen::MatrixXd D(static_cast<Eigen::Index>(nm), k);
  for (std::size_t m = 0; m < nm; ++m) {
    const Profiles cols{&d.R_members[m], &d.theta_members[m], &d.J_members[m],
                        mixture ? &d.f_members[m] : nullptr, mixture ? &d.phi_dn_members[m] : nullptr};
    for (std::size_t i = 0; i < pts.size(); ++i)
      D(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(i)) = value_of(pts[i], cols);
  }
  for (Eigen::Index i = 0; i < k; ++i) {
    double sum = 0;
    int n = 0;
    for (Eigen::Index m = 0; m < D.rows(); ++m)
      if (std::isfinite(D(m, i))) {
        sum += D(m, i);
        ++n;
      }
    if (n < 2) return {};
    for (Eigen::Index m = 0; m < D.rows(); ++m)
      if (!std::isfinite(D(m, i))) D(m, i) = sum / n;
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

std::vector<double> pulls(const std::vector<double>& data, const std::vector<double>& err,
                          const std::vector<double>& model) {
  std::vector<double> p(data.size(), kNaN);
  for (std::size_t b = 0; b < data.size() && b < model.size() && b < err.size(); ++b)
    if (usable(data[b], err[b])) p[b] = (data[b] - model[b]) / err[b];
  return p;
}

void fill_pulls(const JointFitData& d, const std::vector<Point>& pts, const Eigen::VectorXd& y,
                const Eigen::VectorXd& s, JointFormFit& f) {
  f.pull_R = pulls(d.R, d.R_err, f.model.R);
  f.pull_theta = pulls(d.theta, d.theta_err, f.model.theta);
  f.pull_J = pulls(d.J, d.J_err, f.model.J);
  if (f.mixture) {
    f.pull_f = pulls(d.f, d.f_err, f.model.f);
    f.pull_phi = pulls(d.phi_dn, d.phi_dn_err, f.model.phi_dn);
  }
  const Profiles cols = model_columns(f.model);
  double* parts[] = {&f.chi2_R, &f.chi2_theta, &f.chi2_J, &f.chi2_f, &f.chi2_phi};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const double r = (y(k) - value_of(pts[i], cols)) / s(k);
    *parts[static_cast<std::size_t>(pts[i].what)] += r * r;
  }
}

JointFormFit fit_spec(const JointFitData& d, const std::vector<Point>& pts, const Eigen::VectorXd& y,
                      const Eigen::VectorXd& s, const Spec& spec, JointFormFit f, const JointFitOptions& o) {
  const auto t0 = Clock::now();
  Model model(d, pts, spec);
  NonlinearProblem pb;
  pb.y = y;
  pb.sigma = s;
  pb.start = spec.start;
  pb.names = spec.names;
  pb.model = [&](const Eigen::VectorXd& p) { return model.at(p); };
  pb.jacobian = [&](const Eigen::VectorXd& p) { return model.jacobian(p, o.jacobian_step); };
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
  f.best = spec.params(p);
  const Eigen::MatrixXd Jm = model.jacobian(p, o.jacobian_step);
  f.model = model.last_profiles;
  const Eigen::VectorXd w = s.cwiseInverse().cwiseAbs2();
  const Eigen::MatrixXd A = Jm.transpose() * w.asDiagonal() * Jm;
  const Eigen::MatrixXd Ainv = A.completeOrthogonalDecomposition().pseudoInverse();
  // The members' covariance has rank members - 1 at most: with fewer members than parameters + 1 the
  // sandwich would give some combinations of parameters no variance at all.
  const Eigen::MatrixXd S = d.R_members.size() > static_cast<std::size_t>(p.size())
                                ? members_covariance(d, pts, f.mixture)
                                : Eigen::MatrixXd();
  const std::string weights =
      o.smooth_weights > 0
          ? fmt::format("; weights from sigma^2 averaged over {} columns", 2 * o.smooth_weights + 1)
          : std::string();
  if (S.size() > 0) {
    const Eigen::MatrixXd B = Jm.transpose() * w.asDiagonal() * S * w.asDiagonal() * Jm;
    f.covariance = Ainv * B * Ainv;
    f.errors_from = fmt::format("members' covariance (sandwich), {} members{}", d.R_members.size(), weights);
  } else {
    f.covariance = Ainv;
    f.errors_from =
        fmt::format("Jacobian, (J^T W J)^-1{}{}", weights,
                    d.R_members.empty() ? std::string()
                                        : fmt::format(" ({} members: too few for the sandwich's {} "
                                                      "parameters)",
                                                      d.R_members.size(), p.size()));
  }
  f.correlation = correlation_of(f.covariance);
  fill_pulls(d, pts, y, s, f);
  f.solves = model.solves;
  f.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!f.fit.ok()) f.note = f.fit.message;
  return f;
}

// sigma^2 averaged over the usable columns within w of each column (unusable columns stay as they are).
std::vector<double> smoothed(const std::vector<double>& y, const std::vector<double>& s, int w) {
  if (w <= 0) return s;
  std::vector<double> out = s;
  const auto n = static_cast<std::ptrdiff_t>(s.size());
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (!usable(y[static_cast<std::size_t>(i)], s[static_cast<std::size_t>(i)])) continue;
    double sum = 0;
    int count = 0;
    for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, i - w); j <= std::min(n - 1, i + w); ++j) {
      const auto k = static_cast<std::size_t>(j);
      if (!usable(y[k], s[k])) continue;
      sum += s[k] * s[k];
      ++count;
    }
    out[static_cast<std::size_t>(i)] = std::sqrt(sum / count);
  }
  return out;
}

struct Prepared {
  std::vector<Point> pts;
  Eigen::VectorXd y, s;
};

Prepared prepare(const JointFitData& d, const JointFitOptions& o, bool mixture, JointFit& out) {
  const std::size_t n = d.x.size();
  for (const auto* v : {&d.R, &d.R_err, &d.theta, &d.theta_err, &d.J, &d.J_err})
    if (v->size() != n) throw std::invalid_argument("fit_joint: profiles of mismatched length");
  if (mixture)
    for (const auto* v : {&d.f, &d.f_err, &d.phi_dn, &d.phi_dn_err})
      if (v->size() != n) throw std::invalid_argument("fit_joint_mixture: profiles of mismatched length");
  if (!(d.L > 0 && d.Q > 0)) throw std::invalid_argument("fit_joint: L and Q must be positive");
  if (o.theta_stride < 1 || o.cells_per_column < 1)
    throw std::invalid_argument("fit_joint: theta_stride and cells_per_column must be at least 1");
  out.Q = d.Q;
  out.feed_up = d.feed_up;
  out.x_lo = o.lo * d.L;
  out.x_hi = o.hi * d.L;
  Prepared pr;
  pr.pts = fitted_points(d, out.x_lo, out.x_hi, o.theta_stride, mixture);
  pr.y.resize(static_cast<Eigen::Index>(pr.pts.size()));
  pr.s.resize(pr.y.size());
  const Profiles data{&d.R, &d.theta, &d.J, &d.f, &d.phi_dn};
  const int w = o.smooth_weights;
  // theta's fitted points are every stride-th column; its neighbours for the average are the columns between.
  const std::vector<double> R_s = smoothed(d.R, d.R_err, w), th_s = smoothed(d.theta, d.theta_err, w),
                            J_s = smoothed(d.J, d.J_err, w);
  const std::vector<double> f_s = mixture ? smoothed(d.f, d.f_err, w) : std::vector<double>{},
                            phi_s = mixture ? smoothed(d.phi_dn, d.phi_dn_err, w) : std::vector<double>{};
  const Profiles errs{&R_s, &th_s, &J_s, &f_s, &phi_s};
  int* counts[] = {&out.points_R, &out.points_theta, &out.points_J, &out.points_f, &out.points_phi};
  for (std::size_t i = 0; i < pr.pts.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    pr.y(k) = value_of(pr.pts[i], data);
    pr.s(k) = value_of(pr.pts[i], errs);
    ++*counts[static_cast<std::size_t>(pr.pts[i].what)];
  }
  if (out.points_R < 3 || out.points_theta < 3 || out.points_J < 3 ||
      (mixture && (out.points_f < 3 || out.points_phi < 3)))
    throw std::invalid_argument(fmt::format(
        "fit_joint: the window [{:.4g}, {:.4g}] holds {} R, {} theta, {} J{} points (at least 3 each)",
        out.x_lo, out.x_hi, out.points_R, out.points_theta, out.points_J,
        mixture ? fmt::format(", {} f and {} Phi_dn", out.points_f, out.points_phi) : std::string()));
  return pr;
}

// Closure A's angles are the exchange law's neutral angles; the slopes they give are theta_a - q Q/(gamma L)
// (a pure layer of a). Say so when they are not angles of repose.
std::string closure_a_note(const JointParams& p, double Q, double L) {
  const double delta = p.q * Q / (p.gamma * L);
  const double kHalfPi = 1.57079632679489661923, kDeg = 180 / 3.14159265358979323846;
  if (p.theta_up < kHalfPi) return {};
  return fmt::format(
      "theta_up = {:.1f} deg is not an angle of repose: closure A's slope is theta_dn + psi f - q Q/(gamma "
      "L) "
      "(q Q/(gamma L) = {:.1f} deg), so it makes all of theta(x)'s variation a composition effect; a pure up "
      "layer would lie at {:.1f} deg, a pure dn layer at {:.1f} deg",
      p.theta_up * kDeg, delta * kDeg, (p.theta_up - delta) * kDeg, (p.theta_dn - delta) * kDeg);
}

ModelCandidate candidate_of(const JointFormFit& f, int k, int points) {
  if (f.ok) return candidate(f.name, f.fit);
  ModelCandidate c;
  c.name = f.name;
  c.k = k;
  c.dof = points - k;
  c.valid = false;
  c.note = f.note;
  return c;
}

}  // namespace

Measurement JointFormFit::parameter(std::string_view which) const {
  for (std::size_t i = 0; i < fit.names.size(); ++i)
    if (fit.names[i] == which) {
      const auto k = static_cast<Eigen::Index>(i);
      return {fit.parameters(k), covariance.size() ? std::sqrt(covariance(k, k)) : kNaN};
    }
  return {which == "lambda" ? 0.0 : kNaN, kNaN};
}

JointFit fit_joint(const JointFitData& d, const JointParams& start, const JointFitOptions& o) {
  const auto t0 = Clock::now();
  JointFit out;
  const Prepared pr = prepare(d, o, false, out);
  std::vector<ModelCandidate> candidates;
  for (VelocityForm form : o.forms) {
    JointFormFit f;
    f.name = std::string(to_string(form));
    f.form = form;
    const Spec spec = one_species_spec(form, start, d, o.cells_per_column);
    out.forms.push_back(fit_spec(d, pr.pts, pr.y, pr.s, spec, f, o));
    out.solves += out.forms.back().solves;
    candidates.push_back(
        candidate_of(out.forms.back(), static_cast<int>(spec.names.size()), static_cast<int>(pr.pts.size())));
  }
  out.selection = select_model(candidates);
  out.best = out.selection.best;
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

JointFit fit_joint_mixture(const JointFitData& d, const JointParams& start,
                           const std::vector<MixtureClosure>& closures, const JointFitOptions& o) {
  std::vector<std::pair<MixtureClosure, JointParams>> with_starts;
  for (MixtureClosure c : closures) with_starts.emplace_back(c, start);
  return fit_joint_mixture(d, with_starts, o);
}

JointFit fit_joint_mixture(const JointFitData& d,
                           const std::vector<std::pair<MixtureClosure, JointParams>>& closures_and_starts,
                           const JointFitOptions& o) {
  const auto t0 = Clock::now();
  JointFit out;
  const Prepared pr = prepare(d, o, true, out);
  std::vector<ModelCandidate> candidates;
  for (const auto& [closure, start] : closures_and_starts) {
    JointFormFit f;
    f.name = std::string(to_string(closure));
    f.mixture = true;
    f.closure = closure;
    const Spec spec = mixture_spec(closure, start, d, o.cells_per_column);
    out.forms.push_back(fit_spec(d, pr.pts, pr.y, pr.s, spec, f, o));
    JointFormFit& done = out.forms.back();
    if (closure == MixtureClosure::A && done.ok && done.note.empty())
      done.note = closure_a_note(done.best, d.Q, d.L);
    out.solves += done.solves;
    candidates.push_back(candidate_of(done, 6, static_cast<int>(pr.pts.size())));
  }
  out.selection = select_model(candidates);
  out.best = out.selection.best;
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace silofill::compare
