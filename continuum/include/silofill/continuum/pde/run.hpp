// Integrating a scene from an empty silo (or a given state) toward the steady state. The steady state is
// detected, not assumed: at every sample the full right-hand side is evaluated and the run is steady when
// the rise is uniform, max_i |dh_i/dt - Q/L| <= steady_tol Q/L, and the rolling layer is stationary,
// max_i |dR_i/dt| <= steady_tol Q/L. The mass balance sum_i (h_i + R_i) dx_i = Q t is checked at every
// sample: in the co-moving frame it reads sum_i (y_h + y_R) dx_i = 0, without cancellation. With the
// matrix closure the up grains are balanced too (up_mass = Q_up t), the integration goes step by step, and
// after every step the stratigraphy records what was deposited or eroded and sets the buried composition
// the next step erodes.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <vector>

#include "silofill/continuum/pde/integrators.hpp"
#include "silofill/continuum/pde/pde_params.hpp"
#include "silofill/continuum/pde/problem.hpp"
#include "silofill/continuum/pde/rhs.hpp"
#include "silofill/continuum/pde/stratigraphy.hpp"
#include "silofill/continuum/theory_params.hpp"

namespace silofill::continuum::pde {

struct Sample {
  double t = 0;
  double mass_rel_err = 0;   // |sum (h + R) dx - Q t| / (Q t)
  double rise_residual = 0;  // max |dh/dt - Q/L| / (Q/L)
  double roll_residual = 0;  // max |dR/dt| / (Q/L); with the matrix closure also max |d phi/dt| delta/(Q/L)
  double R_min = 0;          // smallest R of any species and cell
  double front_x = 0;        // the left face of the leftmost cell with R > 1e-6 Q/v0 (the toe)
  double R_at_L = 0;         // R of the pouring cell (all species)
  long steps = 0;            // integrator steps so far
};

// The state of a run at a segment boundary (checkpoints, issue 8). With RunOptions::checkpoint_every = K
// the integrator is restarted from the current state after every K samples, in every run, so that a run
// resumed from such a checkpoint takes exactly the steps of an uninterrupted one.
struct RunCheckpoint {
  double t = 0;
  std::vector<double> y;
  std::vector<Sample> samples;
  SolverStats stats;  // of the segments before this boundary
  double mass0 = 0;
  double mass_balance_rel_err = 0, R_min = 0, t_steady = 0;
  bool steady = false, finite = true;
  // The matrix closure's history (empty otherwise): the stratigraphy's layers per cell, the buried
  // composition the next step erodes, the up mass at t = 0 and the largest species imbalance so far.
  std::vector<std::vector<Layer>> layers;
  std::vector<double> buried_phi;
  double up0 = 0, species_balance_rel_err = 0;
};

struct RunOptions {
  bool stop_when_steady = true;
  std::optional<double> t_end;                 // stop here (default: params.t_max)
  Source source;                               // manufactured source (tests)
  const Stratigraphy* stratigraphy = nullptr;  // matrix closure: the pile's history below y0 (default: none)
  int checkpoint_every = 0;                    // samples per segment (0: one segment, no checkpoints)
  std::function<void(const RunCheckpoint&)> on_checkpoint;  // called at every segment boundary
  const RunCheckpoint* resume = nullptr;                    // start from this boundary instead of t = 0
  const std::atomic<bool>* stop = nullptr;  // set: the run ends at the next sample, interrupted
};

struct RunResult {
  Problem problem;
  std::vector<double> y;  // final state (co-moving frame)
  double t = 0;
  bool steady = false;
  double t_steady = 0;                 // first sample found steady (0 if never)
  double mass_balance_rel_err = 0;     // the largest over the samples
  double species_balance_rel_err = 0;  // matrix closure: the largest per-species imbalance over the samples
  Stratigraphy stratigraphy;           // matrix closure: the layers at the end
  double R_min = 0;                    // the smallest over the samples
  bool finite = true;                  // no NaN/Inf in any sample
  std::vector<Sample> samples;
  SolverStats stats;
  double wall_seconds = 0;
  bool interrupted = false;  // stopped by RunOptions::stop before the end
};

// Throws std::invalid_argument when the checkpoint cannot belong to this problem (wrong size).
void check_resumable(const Problem& p, const RunCheckpoint& c);

// Starts from an empty silo (h = 0, R = 0) unless y0 is given. Throws SundialsError if an integrator
// fails and std::invalid_argument for parameters that cannot be discretised.
RunResult run(const TheoryParams& theory, const PdeParams& params, const RunOptions& options = {},
              const std::vector<double>* y0 = nullptr);

// Sample quantities of a state (used by run and by tests).
Sample measure(const System& system, double t, const std::vector<double>& y, double mass0);
double mass(const Problem& p, const std::vector<double>& y);  // sum_i (y_h + sum_s y_R) dx_i
// Matrix closure: up grains in the pile (S + delta (phi - phi_feed)) and rolling, sum over cells times dx.
double up_mass(const Problem& p, const std::vector<double>& y);
// The empty silo: h = R = S = 0, and with the matrix closure an active layer of the feed's composition.
std::vector<double> empty_silo(const Problem& p);

}  // namespace silofill::continuum::pde
