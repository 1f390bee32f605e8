// The comparison of one lattice ensemble with the continuum theory (issue 6): every fit of the fitting layer
// (docs/fits.md) applied to the ensemble's profiles, the bootstrap over members for the headline numbers,
// the model-selection tables, the continuum fitted to the lattice (the joint fit, issue 34), its mass balance
// and the theory's consistency table; the overlay is the joint fit's best model (the one-by-one parameters
// where it does not run). docs/compare.md lists the windows and the criteria.
//
// Windows (stated, not chosen by hand per run):
//   outer region   within the lattice's own [outer_first, outer_last) columns ([0.5 L, 0.9 L)), the part
//                  where theta(x) follows theta_rep - c/x (outer_region's criterion): theta_rep, c, gamma
//   profile window x in [profile_lo L, profile_hi L] (default [0.1 L, 0.9 L]): R linearity, v(x), R_t forms;
//                  the far-wall inner region and the free flight next to the pouring wall are left out
//   mixture range  the automatic criterion of fit_mixture_exponent (resolved run + top cut)
// Points with a non-finite value or a zero standard error (e.g. R = 0 in every member) are left out of
// every fit. Angles in radians.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "silofill/compare/bootstrap.hpp"
#include "silofill/compare/consistency.hpp"
#include "silofill/compare/continuum_cost.hpp"
#include "silofill/compare/exponent_constancy.hpp"
#include "silofill/compare/joint_fit.hpp"
#include "silofill/compare/linearity_fit.hpp"
#include "silofill/compare/mixture_exponent.hpp"
#include "silofill/compare/model_selection.hpp"
#include "silofill/compare/outer_angle_fit.hpp"
#include "silofill/compare/pile_exchange_law.hpp"
#include "silofill/compare/rt_transform_fit.hpp"
#include "silofill/compare/velocity_fit.hpp"
#include "silofill/continuum/pde/pde_params.hpp"
#include "silofill/continuum/pde/profiles.hpp"
#include "silofill/continuum/theory_params.hpp"
#include "silofill/lattice/ensemble.hpp"

namespace silofill::compare {

struct StudyOptions {
  int slope_window = 5;     // lattice.slope_window: theta(x) of one member's h(x)
  double profile_lo = 0.1;  // profile window, fractions of L
  double profile_hi = 0.9;
  // The fixed window of the mixture exponent, fractions of L: r fitted over it whatever the range criterion
  // chooses, with its chi2/dof, so that "one r across the pile" is tested on the same window at every size.
  double r_window_lo = 0.15, r_window_hi = 0.8;
  int bootstrap_resamples = 200;  // 0: no bootstrap
  std::uint64_t bootstrap_seed = 1;
  bool run_continuum = true;
  bool continuum_cost = false;  // with the overlay: its work-precision study (continuum_cost.hpp)
  // With run_continuum: the continuum fitted to R, theta and J (and for two species f and Phi_dn) on the
  // profile window (joint_fit.hpp); its AIC-best model is the overlay (study_joint.cpp).
  bool joint_fit = true;
  int joint_cells_per_column = 2;
  std::vector<VelocityForm> joint_forms{VelocityForm::constant, VelocityForm::conservative,
                                        VelocityForm::paper, VelocityForm::minus};   // one species
  std::vector<MixtureClosure> joint_closures{MixtureClosure::A, MixtureClosure::B};  // two species
};

struct OneSpeciesStudy {
  double x_lo = 0, x_hi = 0;          // the profile window
  double outer_lo = 0, outer_hi = 0;  // the outer region (chosen by outer_region in the lattice's)
  OuterRegion region;                 // how it was chosen
  bool ok = false;                    // outer, gamma, velocity and R_t fits all ran
  OuterAngleFit outer;
  Measurement v_outer;  // weighted mean of v over the outer region (for gamma = v/c)
  Measurement gamma;
  LinearityFit linearity;  // R(x) on the profile window
  VelocityFit velocity;    // v(x) = v0 - a/x
  // theta = theta_rep - (Q/L)/(gamma R) over [0.1 L, 0.9 L] with the measured R (pile_exchange_law.hpp): the
  // continuum overlay's theta_rep and gamma where it fits, since the thin-flow steady state obeys it exactly.
  PileExchangeLaw law;
  Measurement lambda_velocity;  // a gamma/v0
  std::vector<RtFormFit> rt;    // paper, minus, conservative
  ModelTable velocity_forms;
  std::vector<std::string> notes;  // fits that could not run, and why
};

struct MixtureStudy {
  bool ok = false;
  MixtureProfile profile;    // the columns used (see above)
  std::vector<int> columns;  // their indices into the ensemble profiles
  MixtureExponentFit exponent;
  // Closure A over the fixed window [r_window_lo L, r_window_hi L] (StudyOptions); fixed_window_ok when it
  // holds at least 3 columns with both species present and the fit ran.
  MixtureExponentFit fixed_window;
  bool fixed_window_ok = false;
  PhiComparison phi;  // over the r range
  ExponentRange closure_range;
  ClosureFits closures;
  ModelTable closure_table;
  bool closures_ok = false;
  // Fig. 4a inset: J = v_up R_up + v_dn R_dn against R, both fitted by b x on the r range.
  LinearityFit flux_linearity, R_linearity;
  bool flux_ok = false;
  // Is r(x) constant? The segment exponents over the profile window and their spread
  // (exponent_constancy.hpp), from the first-pass logit profile (errors from the measured points), whether or
  // not the r range was found. With the bootstrap: the standard errors over members of each segment's r and
  // of the relative spread (which include the correlation of neighbouring columns); empty / NaN without.
  ExponentConstancy constancy;
  std::vector<double> constancy_r_boot;
  double relative_spread_boot = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> notes;
};

// Bootstrap over members of the headline numbers, in this order (for a mixture, the constancy's segment
// exponents and relative spread follow in the resamples; Study::bootstrap keeps the headline ones).
inline const std::vector<std::string>& headline_names() {
  static const std::vector<std::string> names{
      "theta_rep", "gamma", "v0", "a", "lambda_paper", "lambda_minus", "lambda_conservative", "r"};
  return names;
}

struct ContinuumOverlay {
  bool ok = false;
  std::string note;                // what was fitted into the parameters, or why it failed
  continuum::TheoryParams theory;  // the parameters used
  continuum::pde::PdeProfiles profiles;
  bool steady = false;
  double seconds = 0;
  ContinuumCost cost;  // when asked for and the overlay solved; empty points otherwise
};

// The mass balance of the lattice's rolling layer (issue 34 item 2), on the profile window. The steady state
// takes up the rate actually fed in the window, Q_fed (injected grains per step of the members' windows,
// below the nominal Q where the entry slot was full), so the shares are of Q_fed.
// One way of counting the rolling layer, held against the paper (r_definitions.hpp): v = J/R_def = v0 - a/x
// horizontally and along the surface, and R_def = b x + c on the profile window.
struct RDefinition {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  std::string name;
  Measurement v0{kNone, kNone}, a{kNone, kNone}, v0_along{kNone, kNone}, a_along{kNone, kNone};
  double proportional_chi2_per_dof = kNone;  // R_def = b x
  Measurement offset{kNone, kNone};          // c/b of R_def = b x + c (lattice constants)
  std::string note;                          // why a fit did not run
};

struct MassBalance {
  double Q_nominal = 0, Q_fed = 0;
  Measurement flux_share;   // q of J = q Q_fed x/L (weighted least squares of J = b x, the ensemble's errors)
  Measurement flier_share;  // the same for the fliers' flux JF (NaN when the lattice has no fliers)
  Measurement v_kinematic;  // weighted mean of J/R
  Measurement v_mass;       // weighted mean of Q_fed x/(L R): the speed the mass balance v R = Q x/L asks for
  Measurement moving_share;              // weighted mean of R_moving/R: the movers among the grains R counts
  Measurement v_moving;                  // weighted mean of J/R_moving: the movers' horizontal speed
  Measurement v_moving_along;            // the same along the surface, J/(R_moving cos theta)
  std::vector<RDefinition> definitions;  // R and R_moving against the paper's v0, a and R = b x
};

struct Study {
  bool mixture = false;
  double L = 0, Q = 0;
  int members = 0;
  OneSpeciesStudy one;
  MixtureStudy mix;
  BootstrapResult bootstrap;  // estimates in headline_names() order (empty: not run)
  ContinuumOverlay overlay;
  JointFit joint;           // the continuum fitted to the lattice
  JointFitData joint_data;  // what it was fitted to (the members' values dropped)
  std::string joint_note;   // why there is no joint fit (empty when there is one)
  MassBalance mass;
  std::vector<ConsistencyRow> consistency;  // the theory's relations, both estimates and the pull
};

// Throws std::invalid_argument for an ensemble without members or profiles of mismatched length. Fits that
// cannot run on these data are not errors: they are listed in the notes and their ok flags stay false.
Study analyse(const lattice::EnsembleProfiles& ensemble, const continuum::TheoryParams& theory,
              const continuum::pde::PdeParams& pde, const StudyOptions& options = {});

}  // namespace silofill::compare
