// The implicit R_t solver: evaluations per second, and a side-by-side table of where the naive
// Lambert-W forms with GSL (rho = c W0(e^(eta/c)/c); rho = -k W_-1(-e^(-eta/k)/k)) overflow, underflow
// or lose accuracy, against the 50-digit reference.
//
//   build/release/bench/rt_solver_bench                 # table, then the benchmarks
//   build/release/bench/rt_solver_bench --table-only
#include <benchmark/benchmark.h>
#include <fmt/core.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_sf_lambert.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "silofill/continuum/log_equation.hpp"
#include "silofill/continuum/rt_reference.hpp"

namespace {

using silofill::continuum::Root;
using silofill::continuum::RootStatus;
using silofill::continuum::solve_log_equation;
using silofill::continuum::solve_log_equation_reference;

struct Point {
  double c, eta;
};

std::vector<Point> random_points(double log_kappa_lo, double log_kappa_hi, double log_eta_lo,
                                 double log_eta_hi, int n, bool both_signs) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> lk(log_kappa_lo, log_kappa_hi), le(log_eta_lo, log_eta_hi);
  std::vector<Point> points;
  for (int i = 0; i < n; ++i) {
    const double kappa = std::pow(10.0, lk(rng));
    points.push_back({both_signs && i % 2 ? -kappa : kappa, std::pow(10.0, le(rng))});
  }
  return points;
}

void run(benchmark::State& state, const std::vector<Point>& points) {
  std::size_t i = 0;
  for (auto _ : state) {
    const Point& p = points[i];
    benchmark::DoNotOptimize(solve_log_equation(p.c, p.eta));
    if (++i == points.size()) i = 0;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}

// The typical lattice range: kappa = lambda/(L gamma) in [1e-4, 1e-1], eta = x/L in [5e-3, 1].
void BM_RtPlus_Typical(benchmark::State& s) {
  run(s, random_points(-4, -1, std::log10(5e-3), 0, 4096, false));
}
void BM_RtMinus_Typical(benchmark::State& s) {
  std::vector<Point> p = random_points(-4, -1, std::log10(5e-3), 0, 4096, false);
  for (Point& q : p) q.c = -q.c;
  run(s, p);
}
// The whole tested domain: kappa in [1e-12, 1e3], eta in [1e-300, 1], both signs.
void BM_Rt_FullDomain(benchmark::State& s) { run(s, random_points(-12, 3, -300, 0, 4096, true)); }
// Within 1e-3 of the turning point, where d = (eta - eta*)/k is formed in __float128: the slow path.
void BM_RtMinus_NearTurningPoint(benchmark::State& s) {
  std::vector<Point> p = random_points(-4, -1, 0, 0, 4096, false);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> offset(1e-9, 1e-3);
  for (Point& q : p) {
    const double k = q.c;
    q.c = -k;
    q.eta = k * (1 - std::log(k)) * (1 + offset(rng));
  }
  run(s, p);
}
BENCHMARK(BM_RtPlus_Typical);
BENCHMARK(BM_RtMinus_NearTurningPoint);
BENCHMARK(BM_RtMinus_Typical);
BENCHMARK(BM_Rt_FullDomain);

std::string describe_naive(double argument, double value, int status, double reference) {
  if (std::isinf(argument)) return "overflow: argument inf";
  if (argument == 0.0) return "underflow: argument 0";
  if (status != GSL_SUCCESS || !std::isfinite(value)) return fmt::format("fails: {}", gsl_strerror(status));
  return fmt::format("{:>10.2e}", std::abs(value - reference) / reference);
}

void print_table() {
  gsl_set_error_handler_off();
  struct Row {
    double c, eta;
    const char* note;
  };
  const double k_turn = 1e-3, eta_turn = k_turn * (1 - std::log(k_turn));
  const Row rows[] = {
      {1e-1, 0.8, "typical"},
      {1e-3, 0.8, "hard case 7: e^(eta/c) = e^800"},
      {1e-3, 0.7, ""},
      {1e-2, 1.0, ""},
      {1e-6, 0.5, ""},
      {1e-12, 1.0, ""},
      {1e3, 1e-300, "x -> 0"},
      {-1e-1, 0.8, "typical"},
      {-1e-3, 0.8, "hard case 7: e^(-eta/k) = e^-800"},
      {-1e-2, 1.0, ""},
      {-1e-6, 0.5, ""},
      {-k_turn, eta_turn * (1 + 1e-4), "1e-4 above turning point"},
      {-k_turn, eta_turn * (1 + 1e-8), "1e-8 above turning point"},
      {-k_turn, eta_turn * (1 + 1e-12), "1e-12 above turning point"},
      {-k_turn, eta_turn * (1 - 1e-12), "1e-12 below turning point"},
  };
  fmt::print("Relative error against the 50-digit reference (silofill vs naive GSL Lambert W)\n");
  fmt::print("{:>8} {:>22} {:>10} {:>28}  {}\n", "c", "eta", "silofill", "naive GSL", "");
  for (const Row& r : rows) {
    const Root ref = solve_log_equation_reference(r.c, r.eta);
    const Root got = solve_log_equation(r.c, r.eta);
    gsl_sf_result w{};
    int status;
    double naive, argument;
    if (r.c > 0) {
      argument = std::exp(r.eta / r.c) / r.c;
      status = gsl_sf_lambert_W0_e(argument, &w);
      naive = r.c * w.val;
    } else {
      const double k = -r.c;
      argument = -std::exp(-r.eta / k) / k;
      status = gsl_sf_lambert_Wm1_e(argument, &w);
      naive = -k * w.val;
    }
    if (ref.status != RootStatus::ok) {
      fmt::print("{:>8.0e} {:>22.17g} {:>10} {:>28}  {}\n", r.c, r.eta,
                 got.status == RootStatus::ok ? "SPURIOUS" : "none", fmt::format("{:.6g} (spurious)", naive),
                 r.note);
      continue;
    }
    fmt::print("{:>8.0e} {:>22.17g} {:>10.2e} {:>28}  {}\n", r.c, r.eta,
               std::abs(got.value - ref.value) / ref.value,
               describe_naive(argument, naive, status, ref.value), r.note);
  }
  fmt::print("\n");
}

}  // namespace

int main(int argc, char** argv) {
  print_table();
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--table-only") == 0) return 0;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
