// lambda, the velocity correction v(theta) = v0 + lambda (theta - theta_rep), from the rolling-layer profile
// R(x), for each R_t form of physics.md §2.2 (continuum/rt_equation.hpp), with A = lambda Q/(v0 L gamma):
//
//   paper:         R + A ln(R v0/Q) = Q x/(v0 L)
//   minus:         R - A ln(R v0/Q) = Q x/(v0 L)
//   conservative:  R = Q (x + lambda/gamma)/(v0 L)
//
// The model R(x; ell, v0) with ell = lambda/gamma is fitted to R +- sigma by fit_nonlinear (analytic
// Jacobian; the implicit forms are solved by continuum::solve_rt). R depends on lambda and gamma only through
// ell (kappa = ell/L), so the fit determines ell; lambda = gamma ell with gamma from the outer-angle fit and
// its error propagated. Q and L are the lattice run's; v0 is a second free parameter unless fixed.
//
// The turning point: the minus form with lambda > 0 (and the paper form with lambda < 0) has no solution for
// x < x* (continuum::rt_turning_point_x). A trial step that puts a data point below x* is rejected
// (OutsideModelDomain). The form is reported as RtFitStatus::no_solution when the best fit is pressed
// against that edge: chi2 still falls toward it (FitStatus::not_stationary), or the turning point x*(ell)
// reaches the window's first point within one standard error of ell (x*(ell +- sigma_ell) >= x_first; the
// steep R(x*) lets a fit park its first point there with a spuriously small error). Either way the form
// cannot describe the window without points below its turning point. Nothing crashes and no number from
// below x* is ever used. Within three standard errors the message says the error is not Gaussian.
//
// The sign of lambda: R(x) alone cannot tell the paper form with lambda from the minus form with -lambda
// (the same equation). With LambdaSign::non_negative (default; lambda > 0 is what v = v0 - a/x with a > 0
// says, docs/conventions.md) the fit is restricted to lambda >= 0 and the forms become distinguishable: a
// form whose unrestricted optimum has lambda < 0 is refitted at lambda = 0 and reported at_lambda_bound.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "silofill/compare/nonlinear_fit.hpp"
#include "silofill/continuum/log_equation.hpp"
#include "silofill/continuum/theory_params.hpp"

namespace silofill::compare {

enum class LambdaSign { free, non_negative };

struct RtFitSetup {
  double Q = 0.3;               // feed of the lattice run, particles per step
  double L = 200.0;             // silo width
  Measurement gamma{1.0, 0.0};  // exchange rate (outer-angle fit) for lambda = gamma ell
  bool fit_v0 = true;           // v0 free; otherwise fixed at `v0`
  double v0 =
      std::numeric_limits<double>::quiet_NaN();  // fixed value, or the start (NaN: Q/(b L) from R = b x)
  LambdaSign sign = LambdaSign::non_negative;
  double x_lo = 0.0, x_hi = std::numeric_limits<double>::infinity();  // the window
  FitOptions options;
};

enum class RtFitStatus {
  ok,               // interior minimum
  at_lambda_bound,  // LambdaSign::non_negative and the unrestricted optimum has lambda < 0: lambda = 0
  no_solution,      // the best fit is pressed against the form's turning point (see above); the numbers are
                    // those of the pressed fit, not a description of the data
  not_converged,    // the fit stopped at the iteration limit or without progress
};

std::string_view to_string(RtFitStatus);

struct RtFormFit {
  continuum::RtForm form = continuum::RtForm::paper;
  RtFitStatus status = RtFitStatus::ok;
  std::string message;
  FitResult fit;  // parameters "ell" (= lambda/gamma) and "v0" as fitted (at the bound: "v0" only)
  Measurement ell, lambda, v0, A;  // at the bound ell = lambda = 0 with error NaN
  // For model selection: k counts ell and v0 (when free) even at the bound, so all forms have the same k.
  int k = 0;
  int points = 0;
  double chi2 = 0.0;
  int dof = 0;
  double aic = 0.0;              // chi2 + 2k
  double turning_point_x = 0.0;  // x* at the best fit (0: no turning point)
  // The transform on the window at the best fit: R_t = R + A ln(R v0/Q) (paper), R - A ln(R v0/Q) (minus),
  // R - Q ell/(v0 L) (conservative), error |dR_t/dR| sigma_R; it should follow R_t_line = Q x/(v0 L) (the
  // paper's Fig. 3a inset). NaN where R <= 0 (the logarithm is undefined).
  std::vector<double> x, R, R_err, R_model, R_t, R_t_err, R_t_line;
  bool usable() const { return status == RtFitStatus::ok || status == RtFitStatus::at_lambda_bound; }
};

// Throws std::invalid_argument for bad data (profile_window: lengths, non-finite values, sigma <= 0, x <= 0,
// fewer than 3 points), Q, L or gamma not positive, or fit_v0 = false without a positive v0.
RtFormFit fit_rt_form(continuum::RtForm form, const std::vector<double>& x, const std::vector<double>& R,
                      const std::vector<double>& sigma_R, const RtFitSetup& setup);

// The three forms in the order paper, minus, conservative.
std::vector<RtFormFit> fit_rt_forms(const std::vector<double>& x, const std::vector<double>& R,
                                    const std::vector<double>& sigma_R, const RtFitSetup& setup);

// The model profile R(x_i; ell, v0) of one form, with status no_solution below the turning point.
std::vector<continuum::Root> rt_model_profile(continuum::RtForm form, const std::vector<double>& x, double Q,
                                              double L, double v0, double ell);

// R_t of one measured R (NaN where the logarithm is undefined).
double rt_transform(continuum::RtForm form, double R, double Q, double L, double v0, double ell);

}  // namespace silofill::compare
