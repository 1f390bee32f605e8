// The cost of the joint fit (compare/joint_fit.hpp, issue 34 item 7): one velocity form, or all four, fitted
// to noisy profiles the continuum itself made at L = 200 (the shipped mono scene's size), one core; and each
// mixture closure fitted to profiles its own model made at L = 200 (mixture-B's size, N = L).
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
  state.SetLabel(state.range(0) < 0 ? "all four forms"
                                    : std::string(silofill::compare::to_string(o.forms[0])));
}
BENCHMARK(BM_JointFit)->Arg(-1)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// Closure A's and B's truths near what mixture-B's lattice gives them (docs/compare.md).
JointParams mixture_truth(silofill::compare::MixtureClosure c) {
  JointParams p;
  const bool a = c == silofill::compare::MixtureClosure::A;
  p.theta_up = a ? 2.66 : 1.0;
  p.theta_dn = a ? 1.61 : 0.85;
  p.gamma = a ? 6e-4 : 8e-3;
  p.v0 = a ? 0.75 : 0.28;
  p.q = 0.76;
  p.lambda = 0.3;
  return p;
}

JointFitData mixture_profiles(silofill::compare::MixtureClosure c, double L) {
  JointFitData d;
  d.L = L;
  d.Q = 0.21;
  for (int b = 0; b < static_cast<int>(L); ++b) d.x.push_back(b + 0.5);
  const auto m = silofill::compare::joint_mixture_model(c, mixture_truth(c), L, d.Q, 0.5, d.x, 1, 20000);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> z(0, 1);
  auto add = [&](std::vector<double>& y, std::vector<double>& e, double v, double s) {
    e.push_back(s);
    y.push_back(v + s * z(rng));
  };
  for (std::size_t b = 0; b < d.x.size(); ++b) {
    add(d.R, d.R_err, m.R[b], 0.02 * m.R[b] + 1e-3);
    add(d.theta, d.theta_err, m.theta[b], 0.01);
    add(d.J, d.J_err, m.J[b], 0.02 * m.J[b] + 1e-3);
    add(d.f, d.f_err, m.f[b], 0.01);
    add(d.phi_dn, d.phi_dn_err, m.phi_dn[b], 0.02);
  }
  return d;
}

void BM_JointMixtureFit(benchmark::State& state) {
  const auto c = static_cast<silofill::compare::MixtureClosure>(state.range(0));
  const JointFitData d = mixture_profiles(c, 200);
  JointParams start = mixture_truth(c);
  start.theta_up *= 1.03;
  start.theta_dn *= 0.97;
  start.gamma *= 0.8;
  start.v0 *= 1.1;
  start.lambda = 0.1;
  JointFitOptions o;
  o.cells_per_column = 1;
  int solves = 0;
  for (auto _ : state) {
    const auto fit = silofill::compare::fit_joint_mixture(d, start, {c}, o);
    solves = fit.solves;
    benchmark::DoNotOptimize(fit.best);
  }
  state.counters["solves"] = solves;
  state.SetLabel(std::string(silofill::compare::to_string(c)));
}
BENCHMARK(BM_JointMixtureFit)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
