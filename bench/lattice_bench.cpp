// The lattice engine's cost: one mono.toml member (L = 200, 1e5 particles), particle moves per second, the
// cost of each switchable effect (the same scene with and without it), and the cost of one member for
// L = 100, 200, 400, 800 at a fixed height-to-width ratio (particles = 2.5 L^2, the ratio of mono.toml).
//
// Two species: one member of data/scenes/mixture-B.toml, and what the species bookkeeping costs — the same
// scene run by the one-species instantiation and as two species of equal friction, whose histories are
// identical particle for particle (tests/lattice/species_test.cpp), with and without the observables.
//
//   build/release/bench/lattice_bench --benchmark_min_time=1
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include "silofill/lattice/observables.hpp"
#include "silofill/lattice/silo.hpp"

namespace {

using silofill::lattice::LatticeParams;
using silofill::lattice::Silo;

// The mu pair of data/scenes/mixture-B.toml (docs/calibration.md).
constexpr double kMuUpB = 0.25, kMuDnB = 0.073;

LatticeParams mono(int columns) {
  LatticeParams p;  // the calibrated defaults, as in data/scenes/mono.toml
  p.columns = columns;
  p.Q = 0.3;
  p.mu = 0.25;
  p.particles = static_cast<std::int64_t>(2.5 * columns * columns);
  return p;
}

void fill(benchmark::State& state, const LatticeParams& p) {
  std::int64_t moves = 0, steps = 0, particles = 0;
  for (auto _ : state) {
    Silo s(p, 0);
    // Bounded: with gravity off the entry slot can stay taken, so stop after the steps the feed needs x 4.
    const auto max_steps = static_cast<std::uint32_t>(4.0 * static_cast<double>(p.particles) / p.Q);
    while (s.counters().injected < p.particles && s.steps() < max_steps) s.step();
    moves += s.counters().moves;
    steps += s.steps();
    particles += s.counters().injected;
    benchmark::DoNotOptimize(s.top().data());
  }
  state.counters["moves_per_s"] = benchmark::Counter(static_cast<double>(moves), benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["particles"] = static_cast<double>(p.particles);
  state.SetItemsProcessed(particles);
}

void BM_MonoMember(benchmark::State& s) { fill(s, mono(200)); }
BENCHMARK(BM_MonoMember)->Unit(benchmark::kMillisecond);

// One mono.toml member (1e5 particles) with erosion, in the variant family studied for issue 16
// (docs/calibration.md): bounce-back, g = 1, surface feed, erosion = reflect, support both, rest_fall free,
// wall_support below, loose for 2 steps, g_rest 0.05. Dense piles: more steps per grain than the old model.
void BM_ErosionMember(benchmark::State& s) {
  using namespace silofill::lattice;
  LatticeParams p = mono(200);
  p.reflection = Reflection::bounce_back;
  p.g = 1.0;
  p.feed = Feed::surface;
  p.erosion_on = true;
  p.erosion_mover = ErosionMover::reflect;
  p.support = Support::both;
  p.rest_fall = RestFall::free;
  p.wall_support = WallSupport::below;
  p.loose_until = LooseUntil::steps;
  p.loose_steps = 2;
  p.g_rest = 0.05;
  fill(s, p);
}
BENCHMARK(BM_ErosionMember)->Unit(benchmark::kMillisecond);

// One member of the runners candidate (data/scenes/runners.toml) at L = 200 and 1e5 particles: the surface
// feed, bounce-back, g = 1, erosion = reflect, loose for 2 steps and held, runners maturing at 0.1 per step.
LatticeParams runners(LatticeParams p) {
  using namespace silofill::lattice;
  p.reflection = Reflection::bounce_back;
  p.g = 1.0;
  p.g_loose = 1.0;
  p.feed = Feed::surface;
  p.erosion_on = true;
  p.erosion_mover = ErosionMover::reflect;
  p.loose_until = LooseUntil::steps;
  p.loose_steps = 2;
  p.loose_node = LooseNode::obstacle;
  p.erosion_release = ErosionRelease::run;
  p.run_mature = 0.1;
  p.rest_fall = RestFall::free;
  return p;
}

void BM_RunnersMember(benchmark::State& s) { fill(s, runners(mono(200))); }
BENCHMARK(BM_RunnersMember)->Unit(benchmark::kMillisecond);

// Cost against size on the runners rules (issue 35 item 5): L = 100 ... 800 at 6 L^2 particles, one member
// each. Run one size per process for its peak memory (the counter peak_rss_MiB is the process's high-water
// mark so far):
//   for L in 100 200 400 800; do taskset -c 0 bench/lattice_bench --benchmark_filter="BM_RunnersBySize/$L/";
//   done
void BM_RunnersBySize(benchmark::State& s) {
  LatticeParams p = runners(mono(static_cast<int>(s.range(0))));
  p.particles = 6 * s.range(0) * s.range(0);
  fill(s, p);
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  s.counters["peak_rss_MiB"] = static_cast<double>(u.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_RunnersBySize)
    ->ArgsProduct({{100, 200, 400, 800}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_MemberBySize(benchmark::State& s) { fill(s, mono(static_cast<int>(s.range(0)))); }
BENCHMARK(BM_MemberBySize)->ArgsProduct({{100, 200, 400, 800}})->Unit(benchmark::kMillisecond)->Iterations(1);

// The same scene (L = 200, 2e4 particles) with one effect off: what each effect costs.
void BM_Effects(benchmark::State& s) {
  LatticeParams p = mono(200);
  p.particles = 20000;
  p.gravity_on = s.range(0) & 4;
  p.collisions_on = s.range(0) & 2;
  p.friction_on = s.range(0) & 1;
  fill(s, p);
}
BENCHMARK(BM_Effects)
    ->ArgName("gravity4_collisions2_friction1")
    ->Arg(7)
    ->Arg(6)
    ->Arg(5)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond);

// What the friction code costs when it does nothing: compiled in with mu = mu_wall = 0 against compiled out.
// The dynamics are identical (the friction draws use a stream of their own), so the difference is the cost of
// the code alone. Gravity and collisions share their stream with later rules, so the same comparison would
// change the history; BM_Effects above shows their cost per move instead.
void BM_FrictionCode(benchmark::State& s) {
  LatticeParams p = mono(200);
  p.particles = 20000;
  p.mu = 0.0;
  p.mu_wall = 0.0;
  p.friction_on = s.range(0) != 0;
  fill(s, p);
}
BENCHMARK(BM_FrictionCode)->ArgName("compiled")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

LatticeParams two_species(LatticeParams p, double mu_up, double mu_dn) {
  p.two_species = true;
  p.Q_up = p.Q_dn = 0.5 * p.Q;
  p.mu_up = mu_up;
  p.mu_dn = mu_dn;
  return p;
}

// One member of mixture-B.toml (L = 200, Q_up = Q_dn = 0.15, 1e5 particles): the engine alone (0), and as
// `silofill lattice` runs it, with the observables recorded every step (1).
void BM_MixtureBMember(benchmark::State& s) {
  const LatticeParams p = two_species(mono(200), kMuUpB, kMuDnB);
  if (s.range(0) == 0) return fill(s, p);
  for (auto _ : s) benchmark::DoNotOptimize(silofill::lattice::run_member(p, 0).R.data());
  s.counters["particles"] = static_cast<double>(p.particles);
}
BENCHMARK(BM_MixtureBMember)->ArgName("observables")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The price of species bookkeeping: mono.toml's scene (1e5 particles) by the one-species instantiation
// (species 1) and as two species of equal friction (species 2) — the same history, so the difference is the
// code alone; engine only (observables 0) and with the observables (1).
void BM_SpeciesCode(benchmark::State& s) {
  LatticeParams p = mono(200);
  if (s.range(0) == 2) p = two_species(p, p.mu, p.mu);
  if (s.range(1) == 0) return fill(s, p);
  for (auto _ : s) benchmark::DoNotOptimize(silofill::lattice::run_member(p, 0).R.data());
  s.counters["particles"] = static_cast<double>(p.particles);
}
BENCHMARK(BM_SpeciesCode)
    ->ArgNames({"species", "observables"})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
