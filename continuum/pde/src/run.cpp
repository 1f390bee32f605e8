#include "silofill/continuum/pde/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "silofill/continuum/sundials_check.hpp"

namespace silofill::continuum::pde {

double mass(const Problem& p, const std::vector<double>& y) {
  // Kahan summation: the invariant is checked at 1e-10 relative over sums of 1e4 terms.
  double sum = 0, carry = 0;
  for (int i = 0; i < p.N; ++i) {
    double cell = y[static_cast<std::size_t>(p.h_index(i))];
    for (int s = 0; s < p.species; ++s) cell += y[static_cast<std::size_t>(p.R_index(i, s))];
    const double term = cell * p.dx[static_cast<std::size_t>(i)] - carry;
    const double next = sum + term;
    carry = (next - sum) - term;
    sum = next;
  }
  return sum;
}

double up_mass(const Problem& p, const std::vector<double>& y) {
  double sum = 0, carry = 0;
  for (int i = 0; i < p.N; ++i) {
    const double cell = y[static_cast<std::size_t>(p.S_index(i))] +
                        p.active_layer * (y[static_cast<std::size_t>(p.phi_index(i))] - p.phi_feed) +
                        y[static_cast<std::size_t>(p.R_index(i, 0))];
    const double term = cell * p.dx[static_cast<std::size_t>(i)] - carry;
    const double next = sum + term;
    carry = (next - sum) - term;
    sum = next;
  }
  return sum;
}

std::vector<double> empty_silo(const Problem& p) {
  std::vector<double> y(static_cast<std::size_t>(p.size()), 0.0);
  if (p.matrix)
    for (int i = 0; i < p.N; ++i) y[static_cast<std::size_t>(p.phi_index(i))] = p.phi_feed;
  return y;
}

Sample measure(const System& system, double t, const std::vector<double>& y, double mass0) {
  const Problem& p = *system.problem;
  std::vector<double> f(y.size());
  evaluate(system, Part::all, t, y.data(), f.data());
  const double rate = p.Q / p.L;
  Sample s;
  s.t = t;
  s.mass_rel_err = t > 0 ? std::abs(mass(p, y) - mass0) / (p.Q * t) : 0.0;
  s.R_min = y[1];
  s.front_x = p.L;
  bool front_found = false;
  for (int i = 0; i < p.N; ++i) {
    const double fh = f[static_cast<std::size_t>(p.h_index(i))];
    // f_h = dh/dt - Q/L in the co-moving frame
    s.rise_residual = std::max(s.rise_residual, std::isfinite(fh) ? std::abs(fh) / rate : INFINITY);
    double R = 0;
    for (int k = 0; k < p.species; ++k) {
      const auto j = static_cast<std::size_t>(p.R_index(i, k));
      s.roll_residual = std::max(s.roll_residual, std::isfinite(f[j]) ? std::abs(f[j]) / rate : INFINITY);
      s.R_min = std::min(s.R_min, y[j]);
      R += y[j];
    }
    if (p.matrix) {
      const double fphi = f[static_cast<std::size_t>(p.phi_index(i))] * p.active_layer;
      s.roll_residual = std::max(s.roll_residual, std::isfinite(fphi) ? std::abs(fphi) / rate : INFINITY);
    }
    if (!front_found && R > 1e-6 * p.Q / p.v0) {
      s.front_x = p.xf[static_cast<std::size_t>(i)];
      front_found = true;
    }
    if (i == p.N - 1) s.R_at_L = R;
  }
  return s;
}

void check_resumable(const Problem& p, const RunCheckpoint& c) {
  if (static_cast<int>(c.y.size()) != p.size())
    throw std::invalid_argument("checkpoint: a state of " + std::to_string(c.y.size()) +
                                " unknowns for a problem of " + std::to_string(p.size()));
  const bool has_history = !c.layers.empty() || !c.buried_phi.empty();
  if (p.matrix && (static_cast<int>(c.layers.size()) != p.N || static_cast<int>(c.buried_phi.size()) != p.N))
    throw std::invalid_argument(
        "checkpoint: the matrix closure needs the stratigraphy and the buried "
        "composition of all " +
        std::to_string(p.N) + " cells");
  if (!p.matrix && has_history)
    throw std::invalid_argument("checkpoint: a stratigraphy for a closure without one");
}

RunResult run(const TheoryParams& theory, const PdeParams& params, const RunOptions& options,
              const std::vector<double>* y0) {
  const auto start = std::chrono::steady_clock::now();
  RunResult r;
  r.problem = make_problem(theory, params);
  const Problem& p = r.problem;
  const System system{&p, options.source};
  std::vector<double> y = y0 ? *y0 : empty_silo(p);
  // A given start (a coarser grid's state, interpolated, or Newton's) may hold R slightly below 0: CVODE
  // keeps its constraint R >= 0 only to within its tolerance, and refuses a start that violates it
  // (CV_ILL_INPUT, "y0 fails to satisfy constraints"). Rolling grains are never negative: clip to 0.
  if (y0)
    for (int i = 0; i < p.N; ++i)
      for (int k = 0; k < p.species; ++k) {
        double& R = y[static_cast<std::size_t>(p.R_index(i, k))];
        if (R < 0) R = 0;
      }
  double t = 0;
  SolverStats base;  // of the finished segments
  double mass0 = 0;
  if (options.resume) {
    check_resumable(p, *options.resume);
    const RunCheckpoint& c = *options.resume;
    y = c.y;
    t = c.t;
    r.samples = c.samples;
    base = c.stats;
    mass0 = c.mass0;
    r.mass_balance_rel_err = c.mass_balance_rel_err;
    r.R_min = c.R_min;
    r.steady = c.steady;
    r.t_steady = c.t_steady;
    r.finite = c.finite;
  } else {
    if (static_cast<int>(y.size()) != p.size())
      throw std::invalid_argument("run: initial state of wrong size");
    mass0 = mass(p, y);
    r.R_min = 0;
  }
  double up0 = p.matrix ? up_mass(p, y) : 0.0;
  if (p.matrix && options.resume) {
    const RunCheckpoint& c = *options.resume;
    r.stratigraphy = Stratigraphy(p);
    for (int i = 0; i < p.N; ++i) r.stratigraphy.set_layers(i, c.layers[static_cast<std::size_t>(i)]);
    r.problem.buried_phi = c.buried_phi;
    up0 = c.up0;
    r.species_balance_rel_err = c.species_balance_rel_err;
  } else if (p.matrix) {
    r.stratigraphy = options.stratigraphy ? *options.stratigraphy : Stratigraphy(p);
    for (int i = 0; i < p.N; ++i)
      r.problem.buried_phi[static_cast<std::size_t>(i)] =
          r.stratigraphy.top_phi(i, y[static_cast<std::size_t>(p.phi_index(i))]);
  }

  SundialsContext context;
  auto integrator = make_integrator(system, params, y, t, context);
  const double t_end = options.t_end.value_or(params.t_max);
  const double interval = params.sample_interval > 0 ? params.sample_interval : p.L / p.v0;
  // The step budget (PdeParams::max_steps): checked at every sample, and an advance that alone runs out of
  // it fails inside the integrator (too much work); either way the run ends with a message naming it.
  auto steps_so_far = [&] { return base.steps + integrator->stats().steps; };
  auto over_budget = [&] { return params.max_steps > 0 && steps_so_far() >= params.max_steps; };
  auto budget_error = [&] {
    std::ostringstream m;
    m << "no steady state within the step budget of " << params.max_steps
      << " time steps: stopped at t = " << integrator->t() << " after " << steps_so_far() << " steps";
    return SundialsError(m.str());
  };
  while (t < t_end) {
    // Evenly spaced while the pile forms, then about 50 samples per decade of time.
    // A target within round-off of t_end is t_end (else a restarted integrator would be asked for a step
    // of 1e-13).
    t += std::max(interval, 0.05 * t);
    if (t >= t_end * (1 - 1e-12)) t = t_end;
    try {
      if (p.matrix) {
        // Step by step: the stratigraphy takes each step's deposit or erosion and sets what lies below.
        Problem& live = r.problem;
        while (integrator->t() < t) {
          const double t_before = integrator->t();
          const std::vector<double> y_before = integrator->y();
          integrator->step(t);
          r.stratigraphy.record(p, t_before, y_before, integrator->t(), integrator->y());
          for (int i = 0; i < p.N; ++i)
            live.buried_phi[static_cast<std::size_t>(i)] =
                r.stratigraphy.top_phi(i, y_before[static_cast<std::size_t>(p.phi_index(i))]);
          if (over_budget()) throw budget_error();
        }
      } else {
        integrator->advance(t);
      }
    } catch (const SundialsError&) {
      if (over_budget()) throw budget_error();
      throw;
    }
    Sample s = measure(system, integrator->t(), integrator->y(), mass0);
    if (p.matrix && s.t > 0) {
      const double Q_up = p.Q_s[0];
      r.species_balance_rel_err = std::max(
          r.species_balance_rel_err, std::abs(up_mass(p, integrator->y()) - up0 - Q_up * s.t) / (Q_up * s.t));
    }
    s.steps = base.steps + integrator->stats().steps;
    r.samples.push_back(s);
    r.mass_balance_rel_err = std::max(r.mass_balance_rel_err, s.mass_rel_err);
    r.R_min = std::min(r.R_min, s.R_min);
    if (!std::isfinite(s.mass_rel_err) || !std::isfinite(s.rise_residual) || !std::isfinite(s.R_min))
      r.finite = false;
    const bool steady = s.rise_residual <= params.steady_tol && s.roll_residual <= params.steady_tol;
    if (steady && !r.steady) {
      r.steady = true;
      r.t_steady = s.t;
    }
    if (!r.finite || (steady && options.stop_when_steady)) break;
    if (over_budget()) throw budget_error();
    if (options.checkpoint_every > 0 &&
        r.samples.size() % static_cast<std::size_t>(options.checkpoint_every) == 0) {
      // A segment boundary: restart the integrator from here, in every run, and offer the state.
      accumulate(base, integrator->stats());
      // CVODE starts only from a state inside its constraints: the integrator's R may be -1e-13 within
      // its tolerance; the restart takes max(R, 0) (the same in every run, so resuming stays exact). Without
      // the constraint the state goes on as it is, which keeps the mass balance exact.
      std::vector<double> here = integrator->y();
      if (params.positivity == Positivity::constraint)
        for (int i = 0; i < p.N; ++i)
          for (int k = 0; k < p.species; ++k) {
            double& R = here[static_cast<std::size_t>(p.R_index(i, k))];
            R = std::max(R, 0.0);
          }
      integrator = make_integrator(system, params, here, t, context);
      if (options.on_checkpoint) {
        RunCheckpoint c{t,       here,       r.samples, base,     mass0, r.mass_balance_rel_err,
                        r.R_min, r.t_steady, r.steady,  r.finite, {},    {},
                        0.0,     0.0};
        if (p.matrix) {
          c.layers = r.stratigraphy.cells();
          c.buried_phi = r.problem.buried_phi;
          c.up0 = up0;
          c.species_balance_rel_err = r.species_balance_rel_err;
        }
        options.on_checkpoint(c);
      }
    }
    if (options.stop && options.stop->load()) {
      r.interrupted = true;
      break;
    }
  }
  r.y = integrator->y();
  r.t = integrator->t();
  r.stats = base;
  accumulate(r.stats, integrator->stats());
  r.stats.method = integrator->stats().method;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace silofill::continuum::pde
