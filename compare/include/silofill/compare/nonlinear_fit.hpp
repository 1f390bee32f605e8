// Weighted nonlinear least squares: a thin wrapper over GSL's gsl_multifit_nlinear (trust region;
// Levenberg-Marquardt by default, with optional geodesic acceleration, dogleg, double dogleg or 2D subspace).
//
// The fit minimises chi^2(p) = sum_i ((m_i(p) - y_i)/sigma_i)^2 for a model m(p) given as a std::function,
// with an analytic Jacobian dm_i/dp_j when one is given and GSL's finite differences otherwise. Conventions
// (docs/fits.md):
//   - covariance        = (J^T W J)^-1 with W = diag(1/sigma_i^2), J = dm/dp at the best fit: the parameter
//                         covariance when the sigma_i are the true standard errors of y_i. This is the one
//                         every `error()` reports.
//   - covariance_scaled = covariance * chi^2/dof: the covariance when the sigma_i are right only up to one
//                         common factor (Numerical Recipes 15.6; NaN when dof = 0).
//   - aic = chi^2 + 2k: Akaike's criterion for Gaussian errors of known sigma, up to a constant common to
//   every
//           model fitted to the same data (so only differences between such models mean anything).
// Every GSL error becomes a GslError carrying GSL's own message (GSL's abort handler is replaced for the
// duration of the call, GslErrorScope); bad input throws std::invalid_argument naming the problem.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "silofill/compare/linear_fit.hpp"

namespace silofill::compare {

// A number with its standard error.
struct Measurement {
  double value = 0.0;
  double error = 0.0;
};

// Thrown by a model function for parameters at which the model has no value (an R_t form below its turning
// point, say). The trust-region step that led there is rejected, as a step that does not reduce chi^2 is;
// the fit goes on. Thrown at the start point it is an error.
class OutsideModelDomain : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failure reported by GSL: what() = "<function>: <GSL's reason> (<gsl_strerror(status)>)".
class GslError : public std::runtime_error {
 public:
  GslError(const std::string& what, int gsl_status) : std::runtime_error(what), status_(gsl_status) {}
  int gsl_status() const { return status_; }

 private:
  int status_;
};

// While one exists, GSL's error handler records the message (per thread) instead of aborting; the previous
// handler is restored when the last scope in the process ends. Scopes nest and may exist in several threads.
// GSL's handler is process-wide: code that calls gsl_set_error_handler while a scope is alive in another
// thread has its setting replaced when that scope ends.
class GslErrorScope {
 public:
  GslErrorScope();
  ~GslErrorScope();
  GslErrorScope(const GslErrorScope&) = delete;
  GslErrorScope& operator=(const GslErrorScope&) = delete;

  // Throws GslError for a non-zero GSL status, with the message the handler recorded in this thread.
  static void check(int status, std::string_view function);
  static std::string last_message();  // this thread's last recorded GSL message ("" if none)
};

enum class TrustRegion {
  levenberg_marquardt,  // gsl_multifit_nlinear_trs_lm (default)
  lm_geodesic,    // gsl_multifit_nlinear_trs_lmaccel: LM with geodesic acceleration (finite-difference fvv)
  dogleg,         // gsl_multifit_nlinear_trs_dogleg
  double_dogleg,  // gsl_multifit_nlinear_trs_ddogleg
  subspace_2d,    // gsl_multifit_nlinear_trs_subspace2D
};

enum class FitStatus {
  converged,       // GSL's small-step or small-gradient test passed and the end point is stationary
  not_stationary,  // GSL stopped, but chi^2 still falls along a parameter (gradient_check above tolerance):
                   // the minimum lies on the boundary of the model's domain (see OutsideModelDomain)
  max_iterations,  // the iteration limit was reached first
  no_progress,     // no trial step from the start reduced chi^2 (GSL_ENOPROG on the first iteration) and
                   // the start is not stationary (a stationary start is reported converged)
  singular,        // the Jacobian at the end is rank deficient: the undetermined parameters get an infinite
                   // variance (their covariance rows are otherwise zero, as gsl_multifit_nlinear_covar gives)
};

std::string_view to_string(FitStatus);

struct FitOptions {
  TrustRegion method = TrustRegion::levenberg_marquardt;
  int max_iterations = 500;
  double xtol = 1e-10;               // GSL small-step test: |dx_j| <= xtol (|x_j| + xtol)
  double gtol = 1e-10;               // GSL small-gradient test
  bool central_differences = false;  // finite-difference Jacobian (when none is given): forward or central
  double stationarity_tolerance = 0.01;  // bound on gradient_check for status converged (see FitResult)
};

struct FitResult {
  std::vector<std::string> names;  // parameter names ("p0", "p1", ... when none given)
  Eigen::VectorXd parameters;
  Eigen::MatrixXd covariance;  // (J^T W J)^-1: for sigma that are the true errors (reported by error())
  Eigen::MatrixXd covariance_scaled;  // covariance * chi2/dof: for sigma right up to a common factor
  double chi2 = 0.0;
  int points = 0;    // n
  int k = 0;         // number of fitted parameters
  int dof = 0;       // n - k
  double aic = 0.0;  // chi2 + 2k
  FitStatus status = FitStatus::converged;
  std::string message;  // how the fit stopped, in words
  int iterations = 0;
  int function_evaluations = 0;
  int jacobian_evaluations = 0;
  int rejected_outside_domain = 0;  // trial points at which the model threw OutsideModelDomain
  // max_j 2 |g_j| sqrt(C_jj) with g = J^T W (m - y) at the end: the first-order fall of chi^2 for a
  // one-standard-error step along parameter j. ~0 at an interior minimum; large when the fit is pressed
  // against the edge of the model's domain.
  double gradient_check = 0.0;

  bool ok() const { return status == FitStatus::converged; }
  double error(int i) const;         // sqrt(covariance(i, i))
  double error_scaled(int i) const;  // sqrt(covariance_scaled(i, i))
  Measurement measurement(int i) const { return {parameters(i), error(i)}; }
  double chi2_per_dof() const;                // NaN for dof = 0
  double p_value() const;                     // P(chi2_dof >= chi2), NaN for dof = 0
  int index_of(std::string_view name) const;  // throws std::out_of_range for an unknown name
};

// Model values m_i(p), one per data point, and optionally their Jacobian dm_i/dp_j (n x k).
using ModelFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd& p)>;
using ModelJacobian = std::function<Eigen::MatrixXd(const Eigen::VectorXd& p)>;

struct NonlinearProblem {
  Eigen::VectorXd y;               // data
  Eigen::VectorXd sigma;           // standard errors of y, all > 0
  ModelFunction model;             // required
  ModelJacobian jacobian;          // empty: GSL's finite differences
  Eigen::VectorXd start;           // initial parameters (length k)
  std::vector<std::string> names;  // optional, length k
};

// Throws std::invalid_argument for: no model, k = 0, n < k, sizes that differ, non-finite y, sigma or start,
// sigma <= 0, a model or Jacobian of the wrong size or non-finite at the start, a start outside the model's
// domain, negative xtol or gtol. Throws GslError for a GSL failure; exceptions thrown by the model (other
// than OutsideModelDomain) propagate unchanged. A rank-deficient Jacobian at the end is status singular.
FitResult fit_nonlinear(const NonlinearProblem& problem, const FitOptions& options = {});

// A model linear in its parameters, y = X p, solved exactly (Eigen QR, linear_fit.hpp) and reported in the
// same form (status converged, no iterations). Same input checks as fit_nonlinear.
FitResult fit_linear_model(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& sigma,
                           std::vector<std::string> names = {});

// The data of a profile fit restricted to x in [x_lo, x_hi]: checks that x, y, sigma have one length, are
// finite (x > 0 when positive_x) and sigma > 0 on the window, and returns the window's indices. Throws
// std::invalid_argument naming `who` and the offending index otherwise, and when fewer than min_points lie
// in the window.
std::vector<int> profile_window(std::string_view who, const std::vector<double>& x,
                                const std::vector<double>& y, const std::vector<double>& sigma, double x_lo,
                                double x_hi, int min_points, bool positive_x);

// y(x) = p0 - p1 / x, the form of theta(x) = theta_rep - v/(gamma x) and of v(x) = v0 - a/x: the exact
// weighted linear fit over the points profile_window picks (at least 2), parameters named `names`.
FitResult fit_inverse_law(std::string_view who, const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& sigma, double x_lo, double x_hi,
                          std::vector<std::string> names);

}  // namespace silofill::compare
