#include "silofill/continuum/pde/steady.hpp"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_band.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "silofill/continuum/pde/band_solver.hpp"
#include "silofill/continuum/pde/pseudo_transient.hpp"
#include "silofill/continuum/pde/serial_vector.hpp"
#include "silofill/continuum/sundials_check.hpp"

namespace silofill::continuum::pde {
namespace {

// The coarse transient only has to bring Newton into its basin.
constexpr double kCoarseSteadyTol = 1e-2;
constexpr double kCoarseRtol = 1e-5;
constexpr long kMaxPseudoTransientSteps = 500;
constexpr long kMaxNewtonIters = 100;

// The scene's step budget (0: none) caps the pseudo-transient's steps too.
long pseudo_transient_budget(const PdeParams& params) {
  return params.max_steps > 0 ? std::min(kMaxPseudoTransientSteps, params.max_steps)
                              : kMaxPseudoTransientSteps;
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The Newton system: the steady equations with the wall cell's h row replaced by h_0 = h0_ref.
struct NewtonSystem {
  const System* system;
  double h0_ref;
};

int residual(N_Vector u, N_Vector F, void* data) {
  const auto& ns = *static_cast<const NewtonSystem*>(data);
  try {
    const double* y = N_VGetArrayPointer(u);
    double* f = N_VGetArrayPointer(F);
    evaluate(*ns.system, Part::all, 0.0, y, f);
    const int h0 = ns.system->problem->h_index(0);
    f[h0] = y[h0] - ns.h0_ref;
    return 0;
  } catch (...) {
    return -1;
  }
}

int newton_jacobian(N_Vector u, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector) {
  const auto& ns = *static_cast<const NewtonSystem*>(data);
  try {
    jacobian(*ns.system, Part::all, N_VGetArrayPointer(u), J);
    const int h0 = ns.system->problem->h_index(0);
    const sunindextype last = std::min<sunindextype>(SUNBandMatrix_Columns(J) - 1, h0 + SM_UBAND_B(J));
    for (sunindextype c = std::max<sunindextype>(0, h0 - SM_LBAND_B(J)); c <= last; ++c)
      SM_ELEMENT_B(J, h0, c) = 0.0;
    SM_ELEMENT_B(J, h0, h0) = 1.0;
    return 0;
  } catch (...) {
    return -1;
  }
}

struct NewtonOutcome {
  bool converged = false;
  long iters = 0, func_evals = 0, jac_evals = 0;
  std::string failure;  // the KINSOL flag when it did not converge
};

// KINSOL on one grid; y is updated in place (also when it fails: the last iterate).
NewtonOutcome newton(const System& system, const PdeParams& d, std::vector<double>& y) {
  const Problem& p = *system.problem;
  const sunindextype n = p.size();
  SundialsContext ctx;
  NVectorPtr u(new_serial_vector(n, ctx)), u_scale(new_serial_vector(n, ctx)),
      f_scale(new_serial_vector(n, ctx)), constraints(new_serial_vector(n, ctx));
  for (const auto* v : {u.get(), u_scale.get(), f_scale.get(), constraints.get()})
    check_allocation(v, "new_serial_vector");
  std::copy(y.begin(), y.end(), N_VGetArrayPointer(u.get()));
  double* us = N_VGetArrayPointer(u_scale.get());
  double* fs = N_VGetArrayPointer(f_scale.get());
  double* c = N_VGetArrayPointer(constraints.get());
  const double rate = p.Q / p.L;
  for (int i = 0; i < p.N; ++i) {
    us[p.h_index(i)] = 1.0 / p.L;
    fs[p.h_index(i)] = 1.0 / rate;
    c[p.h_index(i)] = 0.0;
    for (int s = 0; s < p.species; ++s) {
      us[p.R_index(i, s)] = p.v0 / p.Q;
      fs[p.R_index(i, s)] = 1.0 / rate;
      c[p.R_index(i, s)] = 1.0;  // R >= 0
    }
  }
  fs[p.h_index(0)] = 1.0 / p.L;
  MatrixPtr A(new_band_matrix(n, p.bandwidth(), p.bandwidth(), ctx));
  check_allocation(A.get(), "new_band_matrix");
  LinearSolverPtr LS(new_band_solver(A.get(), ctx));
  check_allocation(LS.get(), "new_band_solver");
  SolverMemory mem(SolverKind::kinsol, KINCreate(ctx));
  void* k = mem.get();
  NewtonSystem ns{&system, y[static_cast<std::size_t>(p.h_index(0))]};
  check_kinsol(KINInit(k, residual, u.get()), "KINInit");
  // A failure here is handled (the level falls back to the transient) and reported through the flag:
  // KINSOL must not print it.
  check_kinsol(KINSetErrHandlerFn(
                   k, [](int, const char*, const char*, char*, void*) {}, nullptr),
               "KINSetErrHandlerFn");
  check_kinsol(KINSetUserData(k, &ns), "KINSetUserData");
  check_kinsol(KINSetLinearSolver(k, LS.get(), A.get()), "KINSetLinearSolver");
  check_kinsol(KINSetJacFn(k, newton_jacobian), "KINSetJacFn");
  check_kinsol(KINSetConstraints(k, constraints.get()), "KINSetConstraints");
  check_kinsol(KINSetMaxSetupCalls(k, 1), "KINSetMaxSetupCalls");  // exact Newton: a fresh Jacobian
  check_kinsol(KINSetNumMaxIters(k, kMaxNewtonIters), "KINSetNumMaxIters");
  // Half the criterion, so that the detection below passes without a margin argument.
  check_kinsol(KINSetFuncNormTol(k, 0.5 * d.steady_tol), "KINSetFuncNormTol");
  check_kinsol(KINSetScaledStepTol(k, 1e-15), "KINSetScaledStepTol");
  const int flag = KINSol(k, u.get(), KIN_LINESEARCH, u_scale.get(), f_scale.get());
  NewtonOutcome out;
  out.converged = flag == KIN_SUCCESS || flag == KIN_INITIAL_GUESS_OK;
  if (!out.converged) out.failure = kinsol_flag_name(flag);
  check_kinsol(KINGetNumNonlinSolvIters(k, &out.iters), "KINGetNumNonlinSolvIters");
  check_kinsol(KINGetNumFuncEvals(k, &out.func_evals), "KINGetNumFuncEvals");
  check_kinsol(KINGetNumJacEvals(k, &out.jac_evals), "KINGetNumJacEvals");
  const double* a = N_VGetArrayPointer(u.get());
  std::copy(a, a + n, y.begin());
  return out;
}

// The constant of h that the steady equations leave free, from the mass balance of a run started from
// an empty silo: sum_i (y_h + y_R) dx_i = 0.
void restore_mass(const Problem& p, std::vector<double>& y) {
  const double shift = -mass(p, y) / p.L;
  for (int i = 0; i < p.N; ++i) y[static_cast<std::size_t>(p.h_index(i))] += shift;
}

double residual_of(const Sample& s) { return std::max(s.rise_residual, s.roll_residual); }

// Where the pseudo-transient starts: the rolling layer that carries the feed at v0, R_s = Q_s x/(v0 L)
// at the faces each R_i carries, on a pile at the feed-weighted angle of repose (no exchange yet). Only
// its basin matters: the height constant is restored from the mass balance at the end.
std::vector<double> flux_balanced_guess(const Problem& p) {
  std::vector<double> y = empty_silo(p);
  double theta = 0;
  for (int s = 0; s < p.species; ++s)
    theta += p.Q_s[static_cast<std::size_t>(s)] * p.theta_s[static_cast<std::size_t>(s)];
  theta /= p.Q;
  const double slope = p.slope == SlopeModel::tangent ? std::tan(theta) : theta;
  for (int i = 0; i < p.N; ++i) {
    y[static_cast<std::size_t>(p.h_index(i))] = slope * p.xc[static_cast<std::size_t>(i)];
    for (int s = 0; s < p.species; ++s)
      y[static_cast<std::size_t>(p.R_index(i, s))] =
          p.Q_s[static_cast<std::size_t>(s)] * p.xf[static_cast<std::size_t>(i)] / (p.v0 * p.L);
  }
  return y;
}

// The start of the solve on the coarsest grid that allows one: pseudo-transient continuation from the
// flux-balanced state first, the time integration from an empty silo (the same scene, loose tolerances)
// if that stalls. Both only have
// to bring Newton into its basin. false: the transient failed too and the next grid starts (SundialsError
// when this is the last grid). The transient's samples, mass balance and statistics become the run's.
bool start_level(const TheoryParams& theory, const PdeParams& d, const PdeParams& params, bool last_grid,
                 RunResult& r, SteadyLevel& rec, std::vector<double>& y) {
  r.problem = make_problem(theory, d);
  y = flux_balanced_guess(r.problem);
  const PseudoTransientOutcome pt =
      pseudo_transient(System{&r.problem, {}}, y, kCoarseSteadyTol, pseudo_transient_budget(params));
  rec.steps = pt.steps;
  if (pt.reached) {
    rec.how = "pseudo-transient";
    return true;
  }
  PdeParams coarse_params = d;
  coarse_params.steady_tol = std::max(params.steady_tol, kCoarseSteadyTol);
  coarse_params.rtol = std::max(params.rtol, kCoarseRtol);
  RunResult coarse;
  try {
    coarse = run(theory, coarse_params);
  } catch (const SundialsError& e) {
    if (last_grid)
      throw SundialsError("continuum.method = \"newton\": no grid gave Newton a start; on the last, N = " +
                          std::to_string(d.N) + ", the pseudo-transient stalled (" + pt.failure +
                          ") and the transient failed: " + e.what());
    rec.how = "pseudo-transient stalled (" + pt.failure +
              "), transient failed, start handed to the next grid (" + e.what() + ")";
    return false;
  }
  r.samples = coarse.samples;
  r.finite = coarse.finite;
  r.R_min = coarse.R_min;
  r.mass_balance_rel_err = coarse.mass_balance_rel_err;
  accumulate(r.stats, coarse.stats);
  rec.steps = coarse.stats.steps;
  rec.how = "transient (pseudo-transient stalled: " + pt.failure + ")";
  y = coarse.y;
  r.problem = coarse.problem;
  return true;
}

// A grid where Newton failed, from the state it started with (y is overwritten): pseudo-transient
// continuation to the steady criterion, and where that stalls too the time integration.
void finish_without_newton(const TheoryParams& theory, const PdeParams& params, const PdeParams& d,
                           const System& system, const std::string& newton_failure,
                           const std::vector<double>& y_start, RunResult& r, SteadyLevel& rec,
                           std::vector<double>& y) {
  y = y_start;
  const PseudoTransientOutcome pt =
      pseudo_transient(system, y, 0.5 * params.steady_tol, pseudo_transient_budget(params));
  if (pt.reached) {
    restore_mass(*system.problem, y);
    rec.steps += pt.steps;
    rec.how = "pseudo-transient-fallback (" + newton_failure + ")";
    return;
  }
  PdeParams fallback = params;
  fallback.N = d.N;
  fallback.dx_wall = d.dx_wall;
  RunResult t;
  try {
    t = run(theory, fallback, {}, &y_start);
  } catch (const SundialsError& e) {
    throw SundialsError("continuum.method = \"newton\": Newton did not converge on the grid of N = " +
                        std::to_string(d.N) + " (" + newton_failure + "), nor did the pseudo-transient (" +
                        pt.failure + "), and the transient that replaces them failed: " + e.what());
  }
  accumulate(r.stats, t.stats);
  rec.steps += t.stats.steps;
  rec.how = "transient-fallback (" + newton_failure + "; pseudo-transient: " + pt.failure + ")";
  y = t.y;
  r.finite = r.finite && t.finite;
}

}  // namespace

std::vector<double> interpolate_state(const Problem& from, const std::vector<double>& y, const Problem& to) {
  std::vector<double> out(static_cast<std::size_t>(to.size()));
  for (int i = 0; i < to.N; ++i) {
    const double x = to.xc[static_cast<std::size_t>(i)];
    const auto hi = std::upper_bound(from.xc.begin(), from.xc.end(), x);
    const int j = static_cast<int>(std::clamp<long>(hi - from.xc.begin(), 1, from.N - 1));
    const double x0 = from.xc[static_cast<std::size_t>(j) - 1], x1 = from.xc[static_cast<std::size_t>(j)];
    const double w = (x - x0) / (x1 - x0);  // < 0 or > 1 beyond the outermost centres: extrapolated
    auto lerp = [&](int a, int b) {
      return (1 - w) * y[static_cast<std::size_t>(a)] + w * y[static_cast<std::size_t>(b)];
    };
    out[static_cast<std::size_t>(to.h_index(i))] = lerp(from.h_index(j - 1), from.h_index(j));
    for (int s = 0; s < to.species; ++s)
      out[static_cast<std::size_t>(to.R_index(i, s))] =
          std::max(0.0, lerp(from.R_index(j - 1, s), from.R_index(j, s)));
  }
  return out;
}

SteadyResult solve_steady(const TheoryParams& theory, const PdeParams& params) {
  const auto start = Clock::now();
  if (params.advection != Advection::conservative)
    throw std::invalid_argument(
        "continuum.method: \"newton\" needs continuum.advection = \"conservative\" (the non-conservative "
        "form loses mass, so the rise is not Q/L and the co-moving frame has no fixed point); use "
        "method = \"transient\"");
  if (params.closure == Closure::matrix && theory.mixture)
    throw std::invalid_argument(
        "continuum.method: \"newton\" cannot solve the matrix closure: its stratigraphy is a history, with "
        "no "
        "fixed point; use method = \"transient\"");
  std::vector<int> grids{params.N};
  while (grids.back() % 2 == 0 && grids.back() / 2 >= kMinSequencingCells) grids.push_back(grids.back() / 2);
  std::reverse(grids.begin(), grids.end());

  SteadyResult out;
  RunResult& r = out.run;
  r.stats.method =
      "grid-sequenced Newton (KINSOL line search, banded analytic Jacobian) from a pseudo-transient start "
      "(a coarse " +
      std::string(to_string(params.integrator)) + " transient where it stalls)";
  std::vector<double> y;
  Problem previous;
  bool started = false;  // a start has reached Newton's basin on some grid
  for (std::size_t level = 0; level < grids.size(); ++level) {
    const auto level_start = Clock::now();
    PdeParams d = params;
    d.N = grids[level];
    if (params.grid == Grid::geometric) d.dx_wall = params.dx_wall * params.N / d.N;
    SteadyLevel rec;
    rec.N = d.N;
    if (!started) {
      started = start_level(theory, d, params, level + 1 == grids.size(), r, rec, y);
      if (!started) {
        rec.seconds = seconds_since(level_start);
        out.levels.push_back(rec);
        continue;
      }
    } else {
      const Problem next = make_problem(theory, d);
      y = interpolate_state(previous, y, next);
      r.problem = next;
    }
    const System system{&r.problem, {}};
    const std::vector<double> y_start = y;  // what Newton starts from
    const NewtonOutcome nw = newton(system, d, y);
    r.stats.nonlinear_iters += nw.iters;
    r.stats.rhs_evals += nw.func_evals;
    r.stats.jacobian_evals += nw.jac_evals;
    rec.newton_iters = nw.iters;
    if (rec.how.empty()) rec.how = "newton";
    if (nw.converged)
      restore_mass(r.problem, y);
    else
      finish_without_newton(theory, params, d, system, nw.failure, y_start, r, rec, y);
    const Sample s = measure(system, 0.0, y, 0.0);
    rec.residual = residual_of(s);
    rec.seconds = seconds_since(level_start);
    out.levels.push_back(rec);
    previous = r.problem;
  }
  const System system{&r.problem, {}};
  const Sample s = measure(system, 0.0, y, 0.0);
  r.y = y;
  r.steady = s.rise_residual <= params.steady_tol && s.roll_residual <= params.steady_tol;
  r.R_min = std::min(r.R_min, s.R_min);
  r.finite = r.finite && std::isfinite(s.rise_residual) && std::isfinite(s.roll_residual);
  std::vector<double> f(y.size());
  evaluate(system, Part::all, 0.0, y.data(), f.data());
  double sum = 0;
  for (int i = 0; i < r.problem.N; ++i) {
    double cell = f[static_cast<std::size_t>(r.problem.h_index(i))];
    for (int k = 0; k < r.problem.species; ++k) cell += f[static_cast<std::size_t>(r.problem.R_index(i, k))];
    sum += cell * r.problem.dx[static_cast<std::size_t>(i)];
  }
  out.conservation_rel_err = std::abs(sum) / r.problem.Q;
  r.wall_seconds = seconds_since(start);
  return out;
}

}  // namespace silofill::continuum::pde
