// Parameters of the time-dependent surface-flow integration (issue 4): grid, scheme, integrator,
// tolerances, and the effects that only the PDE has (the thick-flow crossover R_c, the advection form, the
// two-species closure). Filled from the scene's [continuum] table; the physics shared with the closed
// forms (L, Q, v0, gamma, theta_rep, lambda, flow, theta_n, slope, the mixture) comes from TheoryParams.
#pragma once

#include <optional>
#include <string_view>

namespace silofill::continuum::pde {

enum class Grid {
  uniform,    // N equal cells
  geometric,  // first cell dx_wall at the far wall, cell widths growing geometrically to x = L
};

enum class Scheme {
  upwind,  // first order: R from the pouring side, the slope from the far-wall side
  muscl,   // second order, minmod-limited reconstruction of R and of the slope in the exchange
};

enum class Integrator {
  cvode_bdf,    // CVODE BDF, Newton with the banded analytic Jacobian (default)
  arkode_imex,  // ARKODE ARK IMEX: advection explicit, exchange implicit (banded Jacobian)
  arkode_erk,   // ARKODE explicit Runge-Kutta (adaptive embedded pair)
};

enum class Advection {
  conservative,     // dR/dt = d(v R)/dx - Gamma: conserves mass
  nonconservative,  // dR/dt = v(theta) dR/dx - Gamma: loses mass when v depends on theta
};

// How R >= 0 is kept. Both read R as max(R, 0) in the fluxes and the exchange.
enum class Positivity {
  constraint,  // and a SUNDIALS inequality constraint R >= 0 on the integrator (default)
  fluxes,      // the fluxes alone: the state may dip below 0 within the tolerances, the mass balance is exact
};

enum class Exchange {
  dynamic,  // Gamma from theory.flow (thin or thick with the crossover) or the mixture closure
  pinned,   // Gamma = Q/L, theta = theta_rep - Q/(gamma L R): the setting of the implicit R_t equation
};

enum class Method {
  transient,  // integrate in time from an empty silo until the steady state is detected (default)
  newton,     // the steady state directly: grid-sequenced Newton from a coarse transient (steady.hpp)
};

enum class Closure {
  A,       // thick: Gamma_a = gamma (theta_a - theta) R_a / max(R, R_c)
  B,       // thin:  Gamma_a = gamma (theta_a - theta) R_a
  matrix,  // the general collision matrix with an active surface layer and the stratigraphy
           // (matrix_exchange.cpp)
};

// Entries of the collision matrix, index [a][b] for rolling species a on static species b (0 = up, 1 = dn).
// An absent entry takes the preset's value: gamma_ab = theory.gamma, theta_ab = theta_a (the mixture's
// angle of the rolling species), which with matrix_thick = true is closure A and with false closure B
// wherever no species is eroded.
struct CollisionMatrix {
  std::optional<double> gamma[2][2];
  std::optional<double> theta[2][2];
  bool thick = true;          // rates divided by max(R, R_c), as closure A; false: as closure B
  double active_layer = 1.0;  // thickness of the mixed surface layer whose composition the rates see
};

struct PdeParams {
  Method method = Method::transient;
  int N = 400;  // number of finite-volume cells on [0, L]
  Grid grid = Grid::uniform;
  double dx_wall = 1e-3;  // width of the wall cell of the geometric grid
  Scheme scheme = Scheme::upwind;
  Integrator integrator = Integrator::cvode_bdf;
  double rtol = 1e-8;
  double atol = 1e-12;  // absolute tolerance, as a fraction of Q/v0 (R) and of L Q/v0 (h)
  Advection advection = Advection::conservative;
  Positivity positivity = Positivity::constraint;
  Exchange exchange = Exchange::dynamic;
  double R_c = 1e-3;  // crossover of thick flow and closure A: Gamma proportional to R below R_c
  Closure closure = Closure::A;
  CollisionMatrix matrix;  // closure = matrix only
  double D = 0;  // diffusion coefficient of the rolling layer (lattice constants^2 per step); 0 = off
  std::optional<double> theta_max;  // spontaneous erosion above this angle (rad); empty = off
  double erosion_rate = 1.0;        // its rate: height per update step per radian above theta_max
  double kink_width = 1e-3;         // rad: thresholds are rounded over this width (physics.md §3 case 12)
  double t_max = 1e8;               // give up (steady = false) after this many update steps
  // Give up (a SundialsError naming the budget) after this many time steps of the integrator in one run,
  // so that a run that oscillates instead of settling (physics.md §3 case 3) ends; 0: no budget.
  long max_steps = 0;
  double steady_tol = 1e-9;    // steady when max |dh/dt - Q/L| and max |dR/dt| are below steady_tol Q/L
  double sample_interval = 0;  // time between samples of the approach; 0: L/v0
};

std::string_view to_string(Grid);
std::string_view to_string(Scheme);
std::string_view to_string(Integrator);
std::string_view to_string(Advection);
std::string_view to_string(Positivity);
std::string_view to_string(Exchange);
std::string_view to_string(Closure);
std::string_view to_string(Method);
std::optional<Grid> grid_from_string(std::string_view);
std::optional<Scheme> scheme_from_string(std::string_view);
std::optional<Integrator> integrator_from_string(std::string_view);
std::optional<Advection> advection_from_string(std::string_view);
std::optional<Positivity> positivity_from_string(std::string_view);
std::optional<Exchange> exchange_from_string(std::string_view);
std::optional<Closure> closure_from_string(std::string_view);
std::optional<Method> method_from_string(std::string_view);

}  // namespace silofill::continuum::pde
