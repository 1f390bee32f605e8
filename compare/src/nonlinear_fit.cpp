#include "silofill/compare/nonlinear_fit.hpp"

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>

namespace silofill::compare {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// --- GSL error handler: process-wide, reference counted; messages per thread ---------------------------

std::mutex handler_mutex;
int handler_depth = 0;
gsl_error_handler_t* previous_handler = nullptr;
thread_local std::string recorded_message;

void record_gsl_error(const char* reason, const char* file, int line, int gsl_errno) {
  recorded_message =
      fmt::format("{} [{}:{}, gsl_errno {}]", reason ? reason : "?", file ? file : "?", line, gsl_errno);
}

// --- the problem as GSL sees it --------------------------------------------------------------------------

// Residual reported for a trial point outside the model's domain: after GSL's sqrt(W) weighting every
// component is kRejected, so ||f|| exceeds that of any point inside the domain and the trust-region step is
// rejected (trust.c rejects any step with ||f_trial|| >= ||f||).
constexpr double kRejected = 1e100;

struct Context {
  const NonlinearProblem* problem = nullptr;
  std::exception_ptr error;
  int rejected = 0;
};

Eigen::VectorXd view(const gsl_vector* v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v->size));
  for (size_t i = 0; i < v->size; ++i) out(static_cast<Eigen::Index>(i)) = gsl_vector_get(v, i);
  return out;
}

int residual_callback(const gsl_vector* x, void* params, gsl_vector* f) {
  auto& ctx = *static_cast<Context*>(params);
  const NonlinearProblem& pb = *ctx.problem;
  try {
    const Eigen::VectorXd p = view(x);
    Eigen::VectorXd m;
    bool outside = false;
    try {
      m = pb.model(p);
      outside = m.size() == pb.y.size() && !m.allFinite();  // a model that overflows at a wild trial step
    } catch (const OutsideModelDomain&) {
      outside = true;
    }
    if (outside) {
      ++ctx.rejected;
      for (Eigen::Index i = 0; i < pb.y.size(); ++i)
        gsl_vector_set(f, static_cast<size_t>(i), kRejected * pb.sigma(i));
      return GSL_SUCCESS;
    }
    if (m.size() != pb.y.size())
      throw std::invalid_argument(fmt::format(
          "fit_nonlinear: the model returned {} values for {} data points", m.size(), pb.y.size()));
    for (Eigen::Index i = 0; i < m.size(); ++i) gsl_vector_set(f, static_cast<size_t>(i), m(i) - pb.y(i));
    return GSL_SUCCESS;
  } catch (...) {
    ctx.error = std::current_exception();
    return GSL_EBADFUNC;
  }
}

int jacobian_callback(const gsl_vector* x, void* params, gsl_matrix* J) {
  auto& ctx = *static_cast<Context*>(params);
  const NonlinearProblem& pb = *ctx.problem;
  try {
    const Eigen::MatrixXd jac = pb.jacobian(view(x));
    if (jac.rows() != pb.y.size() || jac.cols() != pb.start.size())
      throw std::invalid_argument(fmt::format("fit_nonlinear: the Jacobian is {}x{}, expected {}x{}",
                                              jac.rows(), jac.cols(), pb.y.size(), pb.start.size()));
    if (!jac.allFinite())
      throw std::runtime_error("fit_nonlinear: the Jacobian is not finite at an accepted point");
    for (Eigen::Index i = 0; i < jac.rows(); ++i)
      for (Eigen::Index j = 0; j < jac.cols(); ++j)
        gsl_matrix_set(J, static_cast<size_t>(i), static_cast<size_t>(j), jac(i, j));
    return GSL_SUCCESS;
  } catch (...) {
    ctx.error = std::current_exception();
    return GSL_EBADFUNC;
  }
}

struct WorkspaceDeleter {
  void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};
struct VectorDeleter {
  void operator()(gsl_vector* v) const { gsl_vector_free(v); }
};
struct MatrixDeleter {
  void operator()(gsl_matrix* m) const { gsl_matrix_free(m); }
};

const gsl_multifit_nlinear_trs* trust_region(TrustRegion method) {
  switch (method) {
    case TrustRegion::levenberg_marquardt:
      return gsl_multifit_nlinear_trs_lm;
    case TrustRegion::lm_geodesic:
      return gsl_multifit_nlinear_trs_lmaccel;
    case TrustRegion::dogleg:
      return gsl_multifit_nlinear_trs_dogleg;
    case TrustRegion::double_dogleg:
      return gsl_multifit_nlinear_trs_ddogleg;
    case TrustRegion::subspace_2d:
      return gsl_multifit_nlinear_trs_subspace2D;
  }
  return gsl_multifit_nlinear_trs_lm;
}

std::vector<std::string> parameter_names(std::vector<std::string> names, Eigen::Index k) {
  if (names.empty())
    for (Eigen::Index j = 0; j < k; ++j) names.push_back(fmt::format("p{}", j));
  if (static_cast<Eigen::Index>(names.size()) != k)
    throw std::invalid_argument(
        fmt::format("fit: {} parameter names given for {} parameters", names.size(), k));
  return names;
}

void check_data(std::string_view who, const Eigen::VectorXd& y, const Eigen::VectorXd& sigma,
                Eigen::Index k) {
  if (k == 0) throw std::invalid_argument(fmt::format("{}: no parameters to fit", who));
  if (sigma.size() != y.size())
    throw std::invalid_argument(
        fmt::format("{}: {} data points but {} standard errors", who, y.size(), sigma.size()));
  if (y.size() < k)
    throw std::invalid_argument(
        fmt::format("{}: fewer data points ({}) than parameters ({})", who, y.size(), k));
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y(i))) throw std::invalid_argument(fmt::format("{}: y[{}] is not finite", who, i));
    if (!std::isfinite(sigma(i)))
      throw std::invalid_argument(fmt::format("{}: sigma[{}] is not finite", who, i));
    if (!(sigma(i) > 0.0))
      throw std::invalid_argument(fmt::format("{}: sigma[{}] = {} is not positive", who, i, sigma(i)));
  }
}

void finish(FitResult& r) {
  r.k = static_cast<int>(r.parameters.size());
  r.dof = r.points - r.k;
  r.aic = r.chi2 + 2.0 * r.k;
  r.covariance_scaled = r.dof > 0 ? Eigen::MatrixXd(r.covariance * (r.chi2 / r.dof))
                                  : Eigen::MatrixXd::Constant(r.k, r.k, kNaN);
}

}  // namespace

// --- GslErrorScope ----------------------------------------------------------------------------------------

GslErrorScope::GslErrorScope() {
  const std::lock_guard<std::mutex> lock(handler_mutex);
  if (handler_depth++ == 0) previous_handler = gsl_set_error_handler(&record_gsl_error);
  recorded_message.clear();
}

GslErrorScope::~GslErrorScope() {
  const std::lock_guard<std::mutex> lock(handler_mutex);
  if (--handler_depth == 0) gsl_set_error_handler(previous_handler);
}

void GslErrorScope::check(int status, std::string_view function) {
  if (status == GSL_SUCCESS) return;
  const std::string reason = recorded_message.empty() ? std::string(gsl_strerror(status)) : recorded_message;
  throw GslError(fmt::format("{}: {} ({})", function, reason, gsl_strerror(status)), status);
}

std::string GslErrorScope::last_message() { return recorded_message; }

// --- FitResult --------------------------------------------------------------------------------------------

std::string_view to_string(FitStatus s) {
  switch (s) {
    case FitStatus::converged:
      return "converged";
    case FitStatus::not_stationary:
      return "not_stationary";
    case FitStatus::max_iterations:
      return "max_iterations";
    case FitStatus::no_progress:
      return "no_progress";
    case FitStatus::singular:
      return "singular";
  }
  return "?";
}

double FitResult::error(int i) const { return std::sqrt(covariance(i, i)); }
double FitResult::error_scaled(int i) const { return std::sqrt(covariance_scaled(i, i)); }
double FitResult::chi2_per_dof() const { return dof > 0 ? chi2 / dof : kNaN; }
double FitResult::p_value() const { return dof > 0 ? gsl_cdf_chisq_Q(chi2, dof) : kNaN; }

int FitResult::index_of(std::string_view name) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return static_cast<int>(j);
  throw std::out_of_range(fmt::format("fit result has no parameter '{}'", name));
}

// --- the fits ---------------------------------------------------------------------------------------------

FitResult fit_nonlinear(const NonlinearProblem& pb, const FitOptions& options) {
  if (!pb.model) throw std::invalid_argument("fit_nonlinear: no model function");
  const Eigen::Index n = pb.y.size(), k = pb.start.size();
  check_data("fit_nonlinear", pb.y, pb.sigma, k);
  if (!pb.start.allFinite())
    throw std::invalid_argument("fit_nonlinear: the start parameters are not finite");
  if (options.max_iterations < 1) throw std::invalid_argument("fit_nonlinear: max_iterations < 1");
  if (!(options.xtol >= 0.0) || !(options.gtol >= 0.0) || !std::isfinite(options.xtol) ||
      !std::isfinite(options.gtol) || !(options.stationarity_tolerance > 0.0))
    throw std::invalid_argument("fit_nonlinear: xtol and gtol must be >= 0 and stationarity_tolerance > 0");
  FitResult r;
  r.names = parameter_names(pb.names, k);
  {  // the start must be a point of the model's domain: everything after it is compared with it
    Eigen::VectorXd m0;
    try {
      m0 = pb.model(pb.start);
    } catch (const OutsideModelDomain& e) {
      throw std::invalid_argument(
          fmt::format("fit_nonlinear: the start is outside the model's domain: {}", e.what()));
    }
    if (m0.size() != n)
      throw std::invalid_argument(
          fmt::format("fit_nonlinear: the model returned {} values for {} data points", m0.size(), n));
    if (!m0.allFinite()) throw std::invalid_argument("fit_nonlinear: the model is not finite at the start");
  }

  const GslErrorScope scope;
  Context ctx;
  ctx.problem = &pb;
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = &residual_callback;
  fdf.df = pb.jacobian ? &jacobian_callback : nullptr;
  fdf.fvv = nullptr;
  fdf.n = static_cast<size_t>(n);
  fdf.p = static_cast<size_t>(k);
  fdf.params = &ctx;

  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  params.trs = trust_region(options.method);
  params.fdtype = options.central_differences ? GSL_MULTIFIT_NLINEAR_CTRDIFF : GSL_MULTIFIT_NLINEAR_FWDIFF;

  const std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, fdf.n, fdf.p));
  if (!w) GslErrorScope::check(GSL_ENOMEM, "gsl_multifit_nlinear_alloc");
  const std::unique_ptr<gsl_vector, VectorDeleter> x0(gsl_vector_alloc(fdf.p)),
      weights(gsl_vector_alloc(fdf.n));
  const std::unique_ptr<gsl_matrix, MatrixDeleter> covar(gsl_matrix_alloc(fdf.p, fdf.p));
  if (!x0 || !weights || !covar) GslErrorScope::check(GSL_ENOMEM, "gsl_vector_alloc");
  for (Eigen::Index j = 0; j < k; ++j) gsl_vector_set(x0.get(), static_cast<size_t>(j), pb.start(j));
  for (Eigen::Index i = 0; i < n; ++i)
    gsl_vector_set(weights.get(), static_cast<size_t>(i), 1.0 / (pb.sigma(i) * pb.sigma(i)));

  int status = gsl_multifit_nlinear_winit(x0.get(), weights.get(), &fdf, w.get());
  if (ctx.error) std::rethrow_exception(ctx.error);
  GslErrorScope::check(status, "gsl_multifit_nlinear_winit");

  int info = 0;
  status = gsl_multifit_nlinear_driver(static_cast<size_t>(options.max_iterations), options.xtol,
                                       options.gtol, 0.0, nullptr, nullptr, &info, w.get());
  if (ctx.error) std::rethrow_exception(ctx.error);
  if (status == GSL_EMAXITER && info == GSL_ENOPROG) {
    r.status = FitStatus::no_progress;
    r.message = "no trial step from the start reduced chi2";
  } else if (status == GSL_EMAXITER) {
    r.status = FitStatus::max_iterations;
    r.message = fmt::format("stopped at the iteration limit ({})", options.max_iterations);
  } else {
    GslErrorScope::check(status, "gsl_multifit_nlinear_driver");
    r.status = FitStatus::converged;
    r.message = info == 1   ? "converged: small step"
                : info == 2 ? "converged: small gradient"
                            : fmt::format("converged (info {})", info);
  }

  const gsl_matrix* J = gsl_multifit_nlinear_jac(w.get());
  GslErrorScope::check(gsl_multifit_nlinear_covar(J, 0.0, covar.get()), "gsl_multifit_nlinear_covar");
  const gsl_vector* x = gsl_multifit_nlinear_position(w.get());
  const gsl_vector* f = gsl_multifit_nlinear_residual(w.get());
  r.parameters = view(x);
  r.covariance.resize(k, k);
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = 0; b < k; ++b)
      r.covariance(a, b) = gsl_matrix_get(covar.get(), static_cast<size_t>(a), static_cast<size_t>(b));
  std::string undetermined;  // gsl_multifit_nlinear_covar zeroes the rows of dependent columns
  for (Eigen::Index j = 0; j < k; ++j)
    if (!(r.covariance(j, j) > 0.0) || !std::isfinite(r.covariance(j, j))) {
      r.covariance(j, j) = std::numeric_limits<double>::infinity();
      undetermined += (undetermined.empty() ? "" : ", ") + r.names[static_cast<size_t>(j)];
    }
  r.chi2 = view(f).squaredNorm();
  r.points = static_cast<int>(n);
  r.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w.get()));
  r.function_evaluations = static_cast<int>(fdf.nevalf);
  r.jacobian_evaluations = static_cast<int>(fdf.nevaldf);
  r.rejected_outside_domain = ctx.rejected;

  // g = J^T f from the weighted J and f at the end point (the workspace's g may be one step old).
  Eigen::VectorXd g = Eigen::VectorXd::Zero(k);
  for (Eigen::Index j = 0; j < k; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      g(j) += gsl_matrix_get(J, static_cast<size_t>(i), static_cast<size_t>(j)) *
              gsl_vector_get(f, static_cast<size_t>(i));
  r.gradient_check = 0.0;
  for (Eigen::Index j = 0; j < k; ++j)
    r.gradient_check = std::max(r.gradient_check, 2.0 * std::abs(g(j)) * std::sqrt(r.covariance(j, j)));
  if (!undetermined.empty()) {
    r.status = FitStatus::singular;
    r.message += fmt::format(
        "; the Jacobian at the end is rank deficient: {} not determined (error infinite)", undetermined);
  } else if (r.status == FitStatus::no_progress && r.gradient_check <= options.stationarity_tolerance) {
    // GSL found no step that lowers chi2 because the start already is a stationary point.
    r.status = FitStatus::converged;
    r.message = "converged: the start is already a minimum (no step lowers chi2 and the gradient vanishes)";
  } else if (r.status == FitStatus::converged && !(r.gradient_check <= options.stationarity_tolerance)) {
    r.status = FitStatus::not_stationary;
    r.message += fmt::format(
        "; not stationary (gradient check {:.3g} > {:.3g}): the minimum lies on the edge "
        "of the model's domain",
        r.gradient_check, options.stationarity_tolerance);
  }
  finish(r);
  return r;
}

FitResult fit_linear_model(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& sigma,
                           std::vector<std::string> names) {
  check_data("fit_linear_model", y, sigma, X.cols());
  if (X.rows() != y.size())
    throw std::invalid_argument(
        fmt::format("fit_linear_model: the design has {} rows for {} data points", X.rows(), y.size()));
  if (!X.allFinite()) throw std::invalid_argument("fit_linear_model: the design matrix is not finite");
  FitResult r;
  r.names = parameter_names(std::move(names), X.cols());
  const LinearFit lf = fit_linear(X, y, sigma);
  r.parameters = lf.parameters;
  r.covariance = lf.covariance;  // weighted: (X^T W X)^-1, unscaled
  r.chi2 = lf.chi2;
  r.points = static_cast<int>(y.size());
  r.status = FitStatus::converged;
  r.message = "linear least squares (exact)";
  finish(r);
  return r;
}

std::vector<int> profile_window(std::string_view who, const std::vector<double>& x,
                                const std::vector<double>& y, const std::vector<double>& sigma, double x_lo,
                                double x_hi, int min_points, bool positive_x) {
  if (y.size() != x.size() || sigma.size() != x.size())
    throw std::invalid_argument(fmt::format("{}: x, y and sigma differ in length ({}, {}, {})", who, x.size(),
                                            y.size(), sigma.size()));
  if (std::isnan(x_lo) || std::isnan(x_hi) || !(x_lo <= x_hi))
    throw std::invalid_argument(
        fmt::format("{}: the window [{}, {}] is empty or not a number", who, x_lo, x_hi));
  std::vector<int> idx;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) throw std::invalid_argument(fmt::format("{}: x[{}] is not finite", who, i));
    if (x[i] < x_lo || x[i] > x_hi) continue;
    if (positive_x && !(x[i] > 0.0))
      throw std::invalid_argument(fmt::format("{}: x[{}] = {} is not positive", who, i, x[i]));
    if (!std::isfinite(y[i])) throw std::invalid_argument(fmt::format("{}: y[{}] is not finite", who, i));
    if (!std::isfinite(sigma[i]) || !(sigma[i] > 0.0))
      throw std::invalid_argument(
          fmt::format("{}: sigma[{}] = {} is not positive and finite", who, i, sigma[i]));
    idx.push_back(static_cast<int>(i));
  }
  if (static_cast<int>(idx.size()) < min_points)
    throw std::invalid_argument(fmt::format("{}: {} points in the window [{}, {}], at least {} needed", who,
                                            idx.size(), x_lo, x_hi, min_points));
  return idx;
}

FitResult fit_inverse_law(std::string_view who, const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& sigma, double x_lo, double x_hi,
                          std::vector<std::string> names) {
  const std::vector<int> idx = profile_window(who, x, y, sigma, x_lo, x_hi, 2, true);
  const auto n = static_cast<Eigen::Index>(idx.size());
  Eigen::MatrixXd X(n, 2);
  Eigen::VectorXd yy(n), s(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto j = static_cast<std::size_t>(idx[static_cast<std::size_t>(i)]);
    X(i, 0) = 1.0;
    X(i, 1) = -1.0 / x[j];
    yy(i) = y[j];
    s(i) = sigma[j];
  }
  return fit_linear_model(X, yy, s, std::move(names));
}

}  // namespace silofill::compare
