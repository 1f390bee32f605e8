// The cost of the joint fit (compare/joint_fit.hpp, issue 34 item 7): one velocity form, or all four, fitted
// to noisy profiles the continuum itself made at L = 200 (the shipped mono scene's size), one core.
#include <benchmark/benchmark.h>

#include <random>

#include "silofill/compare/joint_fit.hpp"

namespace {

using silofill::compare::JointFitData;
using silofill::compare::JointFitOptions;
using silofill::compare::JointParams;
using silofill::compare::VelocityForm;

JointFitData profiles(double L) {
  const JointParams truth{1.03, 0.07, 0.41, 0.87, 0.7};
  JointFitData d;
  d.L = L;
  d.Q = 0.3;
  for (int b = 0; b < static_cast<int>(L); ++b) d.x.push_back(b + 0.5);
  const auto m = silofill::compare::joint_model(VelocityForm::conservative, truth, L, d.Q, d.x, 2);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> z(0, 1);
  for (std::size_t b = 0; b < d.x.size(); ++b) {
    d.R_err.push_back(0.02 * m.R[b] + 1e-3);
    d.theta_err.push_back(0.01);
    d.J_err.push_back(0.02 * m.J[b] + 1e-3);
    d.R.push_back(m.R[b] + d.R_err.back() * z(rng));
    d.theta.push_back(m.theta[b] + d.theta_err.back() * z(rng));
    d.J.push_back(m.J[b] + d.J_err.back() * z(rng));
  }
  return d;
}

void BM_JointFit(benchmark::State& state) {
  const JointFitData d = profiles(200);
  JointFitOptions o;
  if (state.range(0) >= 0) o.forms = {static_cast<VelocityForm>(state.range(0))};
  const JointParams start{1.0, 0.05, 0.45, 0.5, 0.8};
  int solves = 0;
  for (auto _ : state) {
    const auto fit = silofill::compare::fit_joint(d, start, o);
    solves = fit.solves;
    benchmark::DoNotOptimize(fit.best);
  }
  state.counters["solves"] = solves;
  state.SetLabel(state.range(0) < 0 ? "all four forms" : std::string(silofill::compare::to_string(o.forms[0])));
}
BENCHMARK(BM_JointFit)->Arg(-1)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
