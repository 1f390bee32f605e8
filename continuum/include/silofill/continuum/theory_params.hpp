// Parameters of the continuum (BCRE / Boutreux-de Gennes) theory of a steadily filled silo.
// Units are lattice units: lengths in lattice constants, times in update steps, fluxes in particles per
// step, angles in radians. See docs/conventions.md for the sign conventions of lambda and of each R_t form.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace silofill::continuum {

// How the velocity correction v(theta) = v0 + lambda (theta - theta_rep) enters the steady state.
enum class RtForm {
  paper,         // R + A ln(R v0/Q) = Q x/(v0 L): the paper's Eq. 3 (default)
  minus,         // R - A ln(R v0/Q) = Q x/(v0 L): non-conservative advection v(theta) dR/dx
  conservative,  // d(v R)/dx = Q/L: R = Q (x + lambda/gamma)/(v0 L), linear
};

// The exchange term Gamma between the rolling and the static phase.
enum class FlowModel {
  thin,   // Gamma = gamma (theta_rep - theta) R   (Boutreux-de Gennes)
  thick,  // Gamma = gamma (theta_n - theta)       (independent of R)
};

// How the angle theta relates to the height profile h(x).
enum class SlopeModel {
  linear,   // theta = dh/dx (small-slope theory, as in BdG)
  tangent,  // tan(theta) = dh/dx (the paper's definition of the measured slope)
};

std::string_view to_string(RtForm);
std::string_view to_string(FlowModel);
std::string_view to_string(SlopeModel);
std::optional<RtForm> rt_form_from_string(std::string_view);
std::optional<FlowModel> flow_model_from_string(std::string_view);
std::optional<SlopeModel> slope_model_from_string(std::string_view);

// Two species with constant angles theta_up > theta_dn (the paper's Eqs. 4-7).
struct MixtureParams {
  double Q_up = 0.15;
  double Q_dn = 0.15;
  double theta_up = 0.0;
  double theta_dn = 0.0;
  std::optional<double> r;  // exponent of Eqs. 4-7; when absent r = gamma psi L / Q (closure A)
};

struct TheoryParams {
  double L = 200.0;        // silo width
  double Q = 0.3;          // total feed (Q_up + Q_dn for a mixture)
  double v0 = 0.9;         // rolling velocity at theta = theta_rep
  double gamma = 1.0;      // exchange rate (per radian per step for thin flow)
  double theta_rep = 0.0;  // angle of repose
  double lambda = 0.0;     // velocity correction dv/dtheta (lattice units per step per radian); 0: constant v
  RtForm rt_form = RtForm::paper;
  FlowModel flow = FlowModel::thin;
  double theta_n = 0.0;  // neutral angle of thick flow
  SlopeModel slope = SlopeModel::linear;
  double x_min = 1.0;  // first grid point of the profiles (the grain-size cutoff near the far wall)
  int points = 200;    // number of profile points in [x_min, L]
  std::optional<MixtureParams> mixture;
};

// A constraint between parameters that no single key's range can express.
struct ParamProblem {
  std::string key;       // dotted scene key the problem is reported at, e.g. "theory.theta_n"
  std::string message;   // what is wrong
  std::string expected;  // what was expected
};

// Cross-parameter checks of a parameter set whose individual values are already in range.
std::vector<ParamProblem> check_theory_params(const TheoryParams& p);

}  // namespace silofill::continuum
