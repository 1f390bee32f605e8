// The PDE from an empty silo to the detected steady state (issue 4 item 8): the one-species problem on
// N = 400 (target 50 ms) and the two-species closure-A problem (target 200 ms), each by the two methods:
// second argument 0 = the transient (CVODE BDF from an empty silo), 1 = grid-sequenced Newton (steady.hpp).
// The parameters are those of data/scenes/continuum-mono.toml and data/scenes/continuum-closureA.toml,
// written out here so that the benchmark links the continuum library only. Counters: integrator steps, RHS
// and Jacobian evaluations, and the accuracy reached (mono: max relative error of R and theta against the
// closed form at the faces x >= 1; closure A: the fitted exponent r against r_theory = 0.3).
//
//   build/release/bench/continuum/continuum_bench --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "silofill/continuum/mixture.hpp"
#include "silofill/continuum/monodisperse.hpp"
#include "silofill/continuum/pde/profiles.hpp"
#include "silofill/continuum/pde/run.hpp"
#include "silofill/continuum/pde/steady.hpp"

namespace {

using namespace silofill::continuum;

constexpr double kDeg = M_PI / 180.0;

pde::RunResult solve(const TheoryParams& t, const pde::PdeParams& d, bool newton) {
  return newton ? pde::solve_steady(t, d).run : pde::run(t, d);
}

void report(benchmark::State& state, const pde::RunResult& r) {
  state.counters["steady"] = r.steady ? 1 : 0;
  state.counters["steps"] = static_cast<double>(r.stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(r.stats.rhs_evals);
  state.counters["jac_evals"] = static_cast<double>(r.stats.jacobian_evals);
  state.counters["t_steady"] = r.t_steady;
}

struct FaceErrors {
  double R = 0, theta = 0;
};

// The largest relative error of R and the largest error of theta (relative, or in rad) at the faces
// x >= x_min against closed forms R_of(x) and theta_of(x).
template <class RofX, class ThetaOfX>
FaceErrors face_errors(const pde::PdeProfiles& pr, double x_min, RofX R_of, ThetaOfX theta_of,
                       bool theta_relative) {
  FaceErrors e;
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    if (pr.x[k] < x_min) continue;
    e.R = std::max(e.R, std::abs(pr.R[k] / R_of(pr.x[k]) - 1));
    const double theta = theta_of(pr.x[k]);
    e.theta = std::max(e.theta, std::abs(theta_relative ? pr.theta[k] / theta - 1 : pr.theta[k] - theta));
  }
  return e;
}

// continuum-mono.toml: thin flow, constant v, N = 400, upwind, CVODE BDF, rtol 1e-6, steady_tol 1e-7.
void BM_MonoSteadyState(benchmark::State& state) {
  TheoryParams t;  // L = 200, Q = 0.3, v0 = 0.9, gamma = 1
  t.theta_rep = 57.0 * kDeg;
  pde::PdeParams d;
  d.N = static_cast<int>(state.range(0));
  d.rtol = 1e-6;
  d.steady_tol = 1e-7;
  pde::RunResult r;
  for (auto _ : state) {
    r = solve(t, d, state.range(1) == 1);
    benchmark::DoNotOptimize(r.y.data());
  }
  report(state, r);
  const FaceErrors e = face_errors(
      pde::profiles(r.problem, r.y), t.x_min, [&](double x) { return thin_flow_R(x, t.Q, t.v0, t.L); },
      [&](double x) { return thin_flow_theta(x, t.theta_rep, t.v0, t.gamma); }, true);
  state.counters["R_max_rel_err"] = e.R;
  state.counters["theta_max_rel_err"] = e.theta;
}
BENCHMARK(BM_MonoSteadyState)->Args({400, 0})->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_MonoSteadyState)->Args({400, 1})->Unit(benchmark::kMillisecond)->Iterations(20);

// Issue 18's problem: thin flow, L = 200, Q = 0.3, v0 = 0.9, gamma = 0.05, theta_rep = 1 rad, N = 400,
// from an empty silo to the steady state; range(0) = 1000 lambda (0: constant v; 100: the velocity-corrected
// lambda = 0.1); range(1) = 0: rtol 1e-6 with the integrator's constraint R >= 0 (the issue's setting), 1:
// rtol 1e-4, atol 1e-10 with continuum.positivity = "fluxes" (the mass balance stays exact) and steady_tol
// 1e-9 (the path needs little accuracy, the end point much; the last decades of steady_tol cost a few steps,
// as BDF's steps are long there: 746 steps at 1e-9 against 745 at 1e-8, docs/performance.md). Counters:
// steps, the largest relative error of R and the largest error of theta (rad: theta passes through 0 near x =
// v0/gamma) at the faces x >= 1 against the closed forms (issue 18 asks <= 1e-7 in <= 25 ms for lambda = 0).
void BM_IssueTransient(benchmark::State& state) {
  TheoryParams t;
  t.gamma = 0.05;
  t.theta_rep = 1.0;
  t.lambda = static_cast<double>(state.range(0)) / 1000.0;
  pde::PdeParams d;
  d.N = 400;
  d.rtol = 1e-6;
  d.steady_tol = 1e-7;
  if (state.range(1) == 1) {
    d.rtol = 1e-4;
    d.atol = 1e-10;
    d.positivity = pde::Positivity::fluxes;
    d.steady_tol = 1e-9;
  }
  pde::RunResult r;
  for (auto _ : state) {
    r = pde::run(t, d);
    benchmark::DoNotOptimize(r.y.data());
  }
  report(state, r);
  const FaceErrors e = face_errors(
      pde::profiles(r.problem, r.y), t.x_min,
      [&](double x) { return conservative_R(x, t.Q, t.v0, t.L, t.lambda, t.gamma); },
      [&](double x) { return conservative_theta(x, t.theta_rep, t.v0, t.lambda, t.gamma); }, false);
  state.counters["R_max_rel_err"] = e.R;
  state.counters["theta_max_abs_err"] = e.theta;
  state.counters["mass_balance_rel_err"] = r.mass_balance_rel_err;
}
BENCHMARK(BM_IssueTransient)->ArgsProduct({{0, 100}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(5);

// continuum-closureA.toml: two species, closure A, R_c = 1e-4, gamma = 0.003 (r = 0.3), N = 400, upwind,
// CVODE BDF, rtol 1e-6, steady_tol 1e-5.
void BM_ClosureASteadyState(benchmark::State& state) {
  TheoryParams t;
  t.gamma = 0.003;
  t.theta_rep = 57.0 * kDeg;
  t.mixture = MixtureParams{0.15, 0.15, 57.0 * kDeg, 57.0 * kDeg - 0.15, std::nullopt};
  t.Q = 0.3;
  pde::PdeParams d;
  d.N = static_cast<int>(state.range(0));
  d.closure = pde::Closure::A;
  d.R_c = 1e-4;
  d.rtol = 1e-6;
  d.steady_tol = 1e-5;
  pde::RunResult r;
  for (auto _ : state) {
    r = solve(t, d, state.range(1) == 1);
    benchmark::DoNotOptimize(r.y.data());
  }
  report(state, r);
  // Least-squares slope of logit(R_up/R) against ln x over [10, 0.9 L], as in the mixture test.
  const pde::PdeProfiles pr = pde::profiles(r.problem, r.y);
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    if (pr.x[k] < 10.0 || pr.x[k] > 0.9 * t.L) continue;
    const double f = pr.R_up[k] / pr.R[k];
    const double X = std::log(pr.x[k]), Y = std::log(f / (1 - f));
    n += 1, sx += X, sy += Y, sxx += X * X, sxy += X * Y;
  }
  state.counters["r_fit"] = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  state.counters["r_theory"] = closure_a_exponent(t.gamma, 0.15, t.L, t.Q);
}
BENCHMARK(BM_ClosureASteadyState)->Args({400, 0})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_ClosureASteadyState)->Args({400, 1})->Unit(benchmark::kMillisecond)->Iterations(10);

}  // namespace

BENCHMARK_MAIN();
