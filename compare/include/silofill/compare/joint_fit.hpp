// The continuum model itself fitted to the lattice (issue 34, physics.md §2.4): one model, fitted once, to
// R(x), theta(x) and the rolling flux J(x) together, drawn with its residuals. The model function is the
// continuum's steady state at the trial parameters, computed the way the continuum module computes it:
//
//   constant v, conservative v(theta)   the Newton steady solve of the surface-flow equations
//                                       (continuum::pde::solve_steady; it falls back on the transient
//                                       where Newton fails), slope tan(theta) = dh/dx, conservative
//                                       advection, N = cells_per_column L upwind cells so that the faces,
//                                       where R and the slope live (physics.md §3 case 18), fall on the
//                                       lattice's column centres
//   paper, minus                        the implicit R_t equation (continuum::solve_rt) and the pinned
//                                       exchange gamma (theta_rep - theta) R = q Q/L; these two forms have no
//                                       co-moving fixed point of the PDE (they do not conserve mass)
//
// Like with like: theta is arctan(dh/dx) as the lattice measures it (the scene's theory.slope does not
// enter); the continuum is fed with the flux its rolling layer carries, q Q (q is a parameter: the lattice's
// rolling layer carries 66-75 % of Q x/L, physics.md §1.7, the fliers the rest), and its J = v R is fitted
// to the lattice's J = sum of the rolling grains' leftward velocities; h is in lattice constants on both
// sides (the lattice's rows x sqrt(3)/2; the continuum's integral of tan theta), compared up to its mean
// over the fit window (the co-moving frame fixes h only up to a constant).
//
// Parameters: theta_rep (rad), gamma (per radian per step), v0, q and, except for the constant form, lambda
// (lattice constants per step per radian). Data: R and J at every column of the window, theta at every
// stride-th column (the windowed slopes then share no column). Errors of the parameters: the sandwich
// A^-1 J^T W S W J A^-1 (A = J^T W J, W = diag 1/sigma^2) with S the members' covariance of the fitted
// points' means, which carries the correlations between columns and between R, theta and J; with fewer
// than 3 members, (J^T W J)^-1. errors_from says which.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "silofill/compare/model_selection.hpp"
#include "silofill/compare/nonlinear_fit.hpp"

namespace silofill::compare {

enum class VelocityForm { constant, conservative, paper, minus };
std::string_view to_string(VelocityForm);
std::optional<VelocityForm> velocity_form_from_string(std::string_view);  // "constant", ..., "minus"

// The lattice profiles the fit sees: ensemble means and standard errors per column, and the members'
// profiles [member][column] for the covariance (may be empty).
struct JointFitData {
  double L = 0, Q = 0;
  std::vector<double> x;
  std::vector<double> R, R_err, theta, theta_err, J, J_err;
  std::vector<std::vector<double>> R_members, theta_members, J_members;
  // Two species (fit_joint_mixture): the feed's up fraction Q_up/Q, f = R_up/R and the deposit's Phi_dn
  // per column, with the members' values (a member without a deposit in a column: NaN there).
  double feed_up = 0.5;
  std::vector<double> f, f_err, phi_dn, phi_dn_err;
  std::vector<std::vector<double>> f_members, phi_dn_members;
};

struct JointParams {
  double theta_rep = 0, gamma = 0, v0 = 0, lambda = 0, q = 1;
  double theta_up = 0, theta_dn = 0;  // two species (theta_rep unused there)
};

enum class MixtureClosure { A, B };
std::string_view to_string(MixtureClosure);
std::optional<MixtureClosure> mixture_closure_from_string(std::string_view);  // "A" or "B"

struct JointFitOptions {
  double lo = 0.1, hi = 0.9;  // the fit window, fractions of L
  int theta_stride = 5;       // the lattice's slope window
  int cells_per_column = 2;   // N = cells_per_column L
  std::vector<VelocityForm> forms{VelocityForm::constant, VelocityForm::conservative, VelocityForm::paper,
                                  VelocityForm::minus};
  double jacobian_step = 1e-6;  // relative step of the forward-difference Jacobian
  int max_iterations = 60;
  // The weights' sigma^2 averaged over the 2 w + 1 neighbouring columns of the same observable (0: each
  // column's own). A column's own sigma comes from the same few members as its value and as the sandwich's
  // covariance there: a point whose spread came out small would get a large weight and a small variance at
  // once, and the errors would come out too small (by about 1.5 with 8 members, issue 34's note).
  int smooth_weights = 3;
};

// The model's profiles at the lattice's columns (NaN where it has no value, e.g. below an R_t form's
// turning point).
struct JointModelProfiles {
  std::vector<double> x, R, theta, J, v, h;
  std::vector<double> R_up, R_dn, f, phi_dn;  // two species
};

struct JointFormFit {
  std::string name;  // the velocity form, or "closure A" / "closure B"
  VelocityForm form = VelocityForm::constant;
  bool mixture = false;
  MixtureClosure closure = MixtureClosure::A;
  bool ok = false;   // the fit ran (FitResult::status says how it stopped)
  std::string note;  // why it did not run, or what to know about it
  FitResult fit;     // parameters named theta_rep, gamma, v0, q(, lambda)
  Eigen::MatrixXd covariance, correlation;
  std::string errors_from;  // "members' covariance (sandwich), n members" or "Jacobian, (J^T W J)^-1"
  JointParams best;
  Measurement parameter(std::string_view which) const;  // value and error; NaN error when not fitted
  JointModelProfiles model;                             // at every column
  std::vector<double> pull_R, pull_theta, pull_J;       // (lattice - model)/sigma at every column
  std::vector<double> pull_f, pull_phi;                 // two species
  double chi2_R = 0, chi2_theta = 0, chi2_J = 0;        // the fitted points' contributions
  double chi2_f = 0, chi2_phi = 0;
  int solves = 0;  // model evaluations (continuum solves)
  double seconds = 0;
};

struct JointFit {
  double Q = 0;               // the feed the model is fed a share q of (JointFitData::Q)
  double feed_up = 0.5;       // two species: Q_up/Q
  double x_lo = 0, x_hi = 0;  // the window, lattice units
  int points_R = 0, points_theta = 0, points_J = 0, points_f = 0, points_phi = 0;
  std::vector<JointFormFit> forms;  // in options.forms order
  ModelTable selection;             // AIC over the forms that ran
  int best = -1;                    // index into forms (-1: none ran)
  int solves = 0;
  double seconds = 0;
  const JointFormFit* best_fit() const {
    return best >= 0 ? &forms[static_cast<std::size_t>(best)] : nullptr;
  }
};

// The step budget of a model solve whose Newton fails and falls back on the pseudo-transient and transient
// starts (steady.hpp): at a wild trial point of the fit those can take millions of steps, so a trial point
// gets kJointTrialStepBudget (then it is outside the model's domain and the step is rejected); the start
// point, which must have a value, gets kJointStartStepBudget.
inline constexpr long kJointTrialStepBudget = 500;
inline constexpr long kJointStartStepBudget = 20000;

// The continuum's steady state at p for a form, at the columns x (ascending, in (0, L)). Throws
// OutsideModelDomain where the model has no value (gamma, v0 or q not positive, a solve that fails).
JointModelProfiles joint_model(VelocityForm form, const JointParams& p, double L, double Q,
                               const std::vector<double>& x, int cells_per_column,
                               long step_budget = kJointTrialStepBudget);

// Two species, constant angles theta_up > theta_dn, v = v0 + lambda (theta - theta_up) (physics.md §2.3;
// lambda = 0: constant v), the feed q Q split as feed_up : 1 - feed_up; f = R_up/R and
// phi_dn = Gamma_dn / sum Gamma:
//   closure A (thick, Gamma_a = gamma (theta_a - theta) R_a / max(R, R_c)): its exact steady state, the
//     paper's Eqs. 4-7 with r = gamma psi L/(q Q) and theta = theta_dn + psi f - q Q/(gamma L) (v does not
//     enter f or theta), R = q Q x/(L v(theta)); NaN at columns where R < R_c (the thin crossover at the
//     wall). The test holds it to the Newton steady state of the PDE, which at the lattice's parameters
//     (R_c = 1e-3, gamma ~ 0.01) is too stiff to settle within a trial's budget (issue 34's note).
//   closure B (thin): the Newton steady state of the PDE.
JointModelProfiles joint_mixture_model(MixtureClosure closure, const JointParams& p, double L, double Q,
                                       double feed_up, const std::vector<double>& x, int cells_per_column,
                                       long step_budget = kJointTrialStepBudget);

// Throws std::invalid_argument for profiles of mismatched length or a window with too few points; a form
// whose fit cannot run is kept with ok = false and a note.
JointFit fit_joint(const JointFitData& data, const JointParams& start, const JointFitOptions& options = {});

// Two species: theta_up, theta_dn, gamma, v0, q and lambda fitted to R, theta, J, f and Phi_dn for each
// closure (f and Phi_dn on the window's columns where they have an error), AIC over the closures.
JointFit fit_joint_mixture(const JointFitData& data, const JointParams& start,
                           const std::vector<MixtureClosure>& closures = {MixtureClosure::A,
                                                                          MixtureClosure::B},
                           const JointFitOptions& options = {});
// The same with a start of its own for each closure (their steady states differ: closure A's theta does not
// approach theta_a, so its angles and gamma start elsewhere).
JointFit fit_joint_mixture(const JointFitData& data,
                           const std::vector<std::pair<MixtureClosure, JointParams>>& closures_and_starts,
                           const JointFitOptions& options = {});

}  // namespace silofill::compare
