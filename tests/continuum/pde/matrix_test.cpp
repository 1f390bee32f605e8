// The general collision matrix with the active layer and the stratigraphy (matrix_exchange.cpp,
// stratigraphy.hpp): the preset against closure A, the per-species mass balance, and erosion taking the
// buried composition.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "silofill/continuum/pde/profiles.hpp"
#include "silofill/continuum/pde/run.hpp"
#include "silofill/continuum/pde/steady.hpp"

namespace silofill::continuum::pde {
namespace {

constexpr double kThetaUp = 57.0 * M_PI / 180.0;

TheoryParams mixture_silo(double gamma) {
  TheoryParams t;  // L = 200, v0 = 0.9
  t.gamma = gamma;
  t.mixture = MixtureParams{0.15, 0.15, kThetaUp, kThetaUp - 0.15, std::nullopt};
  t.Q = 0.3;
  return t;
}

// gamma = 0.0075 gives r = gamma psi L / Q = 0.75 < 1: theta stays below both angles (no erosion), where
// the preset is closure A exactly (up to the kink rounding, which is zero more than kink_width away).
TEST(PdeMatrix, PresetIsClosureAWithoutErosion) {
  const TheoryParams t = mixture_silo(0.0075);
  PdeParams d;
  d.N = 100;
  d.R_c = 1e-4;
  d.rtol = 1e-8;
  d.steady_tol = 1e-6;
  d.closure = Closure::A;
  const SteadyResult a = solve_steady(t, d);
  ASSERT_TRUE(a.run.steady);
  d.closure = Closure::matrix;
  const RunResult m = run(t, d);
  ASSERT_TRUE(m.steady);
  EXPECT_LT(m.mass_balance_rel_err, 1e-10);
  EXPECT_LT(m.species_balance_rel_err, 1e-9);
  const PdeProfiles pa = profiles(a.run.problem, a.run.y), pm = profiles(m.problem, m.y);
  double df = 0, dphi = 0;
  for (std::size_t k = 0; k < pa.x.size(); ++k) {
    if (pa.x[k] < 10.0) continue;
    df = std::max(df, std::abs(pm.R_up[k] / pm.R[k] - pa.R_up[k] / pa.R[k]));
    dphi = std::max(dphi, std::abs(pm.phi_up[k] - pa.phi_up[k]));
  }
  std::printf("matrix preset vs closure A (N = 100): max |df| = %.3g, max |dPhi| = %.3g, t_steady = %g\n", df,
              dphi, m.t_steady);
  // The transient stops at a residual of 1e-6 of Q/L: differences of ~1e-5 in f; an O(0.1) change of f
  // over the silo separates a wrong matrix from the preset.
  EXPECT_LT(df, 1e-4);
  EXPECT_LT(dphi, 1e-3);
  // The active layer carries the deposit's composition in the steady state.
  for (int i = 1; i < m.problem.N; ++i)
    EXPECT_NEAR(m.y[static_cast<std::size_t>(m.problem.phi_index(i))],
                pm.phi_up[static_cast<std::size_t>(i) - 1], 1e-3);
}

// Spontaneous erosion of a pile built as dn below and a layer of up on top: the rolling layer first fills
// with up grains, then, when the up layer is gone, with dn. Without the history the same pile (whose
// surface is up) erodes up grains only. Both keep the per-species balance.
// The erosion scene: a steep pile (slope 1.2, its surface up) with no feed to speak of and no collisions;
// with the history, 1 of up lies on dn in every cell.
struct ErosionScene {
  TheoryParams t;
  PdeParams d;
  Problem p;
  std::vector<double> y0;
  Stratigraphy strata;
};

ErosionScene erosion_scene(bool with_history) {
  ErosionScene e;
  e.t = mixture_silo(0.0);  // no collisions: erosion only
  e.t.mixture->Q_up = e.t.mixture->Q_dn = 1e-6;
  e.t.Q = 2e-6;
  e.d.N = 40;
  e.d.closure = Closure::matrix;
  e.d.matrix.active_layer = 0.5;
  e.d.theta_max = 1.1;
  e.d.erosion_rate = 0.05;
  e.d.t_max = 400.0;
  e.p = make_problem(e.t, e.d);
  e.y0 = empty_silo(e.p);
  e.strata = Stratigraphy(e.p);
  for (int i = 0; i < e.p.N; ++i) {
    const double h = 1.2 * e.p.xc[static_cast<std::size_t>(i)];
    e.y0[static_cast<std::size_t>(e.p.h_index(i))] = h;
    e.y0[static_cast<std::size_t>(e.p.phi_index(i))] = 1.0;                // the surface is up
    if (with_history) e.strata.set_layers(i, {{h - 1.0, 0.0}, {h, 1.0}});  // 1 of up on dn
  }
  return e;
}

RunResult erode(bool with_history, double* dn_rolling, double* up_rolling) {
  const ErosionScene e = erosion_scene(with_history);
  const TheoryParams& t = e.t;
  const PdeParams& d = e.d;
  const Problem& p = e.p;
  RunOptions o;
  o.stop_when_steady = false;
  o.t_end = 400.0;  // e S(0.1) t = 0.05 * 0.1 * 400 = 2 of erosion: through the up layer into the dn
  if (with_history) o.stratigraphy = &e.strata;
  const RunResult r = run(t, d, o, &e.y0);
  *dn_rolling = *up_rolling = 0;
  for (int i = 0; i < p.N; ++i) {
    *up_rolling += r.y[static_cast<std::size_t>(p.R_index(i, 0))] * p.dx[static_cast<std::size_t>(i)];
    *dn_rolling += r.y[static_cast<std::size_t>(p.R_index(i, 1))] * p.dx[static_cast<std::size_t>(i)];
  }
  return r;
}

TEST(PdeMatrix, ErosionTakesTheBuriedComposition) {
  double dn_with = 0, up_with = 0, dn_without = 0, up_without = 0;
  const RunResult with = erode(true, &dn_with, &up_with);
  const RunResult without = erode(false, &dn_without, &up_without);
  std::printf("rolling after erosion: with history up %.4g dn %.4g; without up %.4g dn %.4g\n", up_with,
              dn_with, up_without, dn_without);
  // The run's balances are relative to the fed Q t, tiny here (8e-4); the absolute imbalance must be
  // round-off of the pile's content (sum h dx = 1.2 L^2 / 2 = 24000): below 1e-13 of it (measured 1e-14).
  for (const RunResult* r : {&with, &without}) {
    EXPECT_TRUE(r->finite);
    const double fed = r->problem.Q * r->t, content = 1.2 * 200.0 * 200.0 / 2;
    EXPECT_LT(r->mass_balance_rel_err * fed, 1e-13 * content);
    EXPECT_LT(r->species_balance_rel_err * fed / 2, 1e-13 * content);
  }
  EXPECT_GT(dn_with, 0.2 * (dn_with + up_with));            // the buried dn came up
  EXPECT_LT(dn_without, 1e-3 * (dn_without + up_without));  // only up (and the tiny feed)
}

TEST(PdeMatrix, StratigraphyRecordsDepositsAndErosion) {
  TheoryParams t = mixture_silo(0.003);
  PdeParams d;
  d.N = 4;
  d.closure = Closure::matrix;
  d.matrix.active_layer = 1.0;  // resolution 0.1
  const Problem p = make_problem(t, d);
  Stratigraphy s(p);
  std::vector<double> a = empty_silo(p), b = a;
  const int h = p.h_index(2), S = p.S_index(2);
  b[static_cast<std::size_t>(h)] = 2.0;  // 2 of deposit, of which 0.5 up
  b[static_cast<std::size_t>(S)] = 0.5;
  s.record(p, 0.0, a, 0.0, b);
  EXPECT_DOUBLE_EQ(s.top_phi(2, -1), 0.25);
  a = b;
  b[static_cast<std::size_t>(h)] = 3.0;  // 1 of pure up
  b[static_cast<std::size_t>(S)] = 1.5;
  s.record(p, 0.0, a, 0.0, b);
  EXPECT_DOUBLE_EQ(s.top_phi(2, -1), 1.0);
  a = b;
  b[static_cast<std::size_t>(h)] = 1.5;  // erode through the up layer into the first
  s.record(p, 0.0, a, 0.0, b);
  EXPECT_DOUBLE_EQ(s.top_phi(2, -1), 0.25);
  ASSERT_EQ(s.cells()[2].size(), 1u);
  EXPECT_DOUBLE_EQ(s.cells()[2][0].top, 1.5);
  EXPECT_EQ(s.top_phi(1, -1), -1);  // untouched cell: the floor
}

// Checkpoints of the matrix closure: the run of the erosion scene above in segments of 3 samples, resumed
// from a middle boundary, ends bit for bit where the uninterrupted one does — state, samples, the
// stratigraphy's layers and the species balance — because the checkpoint carries the layers, the buried
// composition and the up mass at t = 0. Without the history a resume is refused.
TEST(PdeMatrix, ResumedRunEqualsUninterruptedWithItsStratigraphy) {
  ErosionScene e = erosion_scene(true);
  e.d.sample_interval = 20.0;  // 20 samples: 6 segments
  const TheoryParams& t = e.t;
  const PdeParams& d = e.d;
  const Problem& p = e.p;
  const std::vector<double>& y0 = e.y0;
  const Stratigraphy& strata = e.strata;
  std::vector<RunCheckpoint> checkpoints;
  RunOptions o;
  o.stop_when_steady = false;
  o.t_end = 400.0;
  o.stratigraphy = &strata;
  o.checkpoint_every = 3;
  o.on_checkpoint = [&](const RunCheckpoint& c) { checkpoints.push_back(c); };
  const RunResult whole = run(t, d, o, &y0);
  ASSERT_GE(checkpoints.size(), 2u);
  const RunCheckpoint middle = checkpoints[checkpoints.size() / 2];
  ASSERT_EQ(middle.layers.size(), static_cast<std::size_t>(p.N));
  RunOptions again = o;
  again.stratigraphy = nullptr;  // the checkpoint's own
  again.resume = &middle;
  again.on_checkpoint = {};
  const RunResult resumed = run(t, d, again, &y0);
  EXPECT_EQ(resumed.y, whole.y);
  EXPECT_EQ(resumed.t, whole.t);
  ASSERT_EQ(resumed.samples.size(), whole.samples.size());
  for (std::size_t k = 0; k < whole.samples.size(); ++k) {
    EXPECT_EQ(resumed.samples[k].t, whole.samples[k].t);
    EXPECT_EQ(resumed.samples[k].mass_rel_err, whole.samples[k].mass_rel_err);
    EXPECT_EQ(resumed.samples[k].steps, whole.samples[k].steps);
  }
  EXPECT_EQ(resumed.species_balance_rel_err, whole.species_balance_rel_err);
  ASSERT_EQ(resumed.stratigraphy.cells().size(), whole.stratigraphy.cells().size());
  for (std::size_t i = 0; i < whole.stratigraphy.cells().size(); ++i) {
    const auto &a = resumed.stratigraphy.cells()[i], &b = whole.stratigraphy.cells()[i];
    ASSERT_EQ(a.size(), b.size()) << "cell " << i;
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].top, b[k].top);
      EXPECT_EQ(a[k].phi_up, b[k].phi_up);
    }
  }
  RunCheckpoint bare = middle;
  bare.layers.clear();
  bare.buried_phi.clear();
  again.resume = &bare;
  EXPECT_THROW(run(t, d, again, &y0), std::invalid_argument);
}

// Erosion below the floor (the model's h may fall under 0 next to the far wall) leaves a layer of no
// thickness; the next deposits must set its composition, not mix with a negative thickness (that gave a
// NaN up fraction: 63 NaN entries in continuum-matrix.toml's stratigraphy.csv before the fix).
TEST(PdeMatrix, DepositOnAnErodedFloorTakesTheDepositComposition) {
  TheoryParams t = mixture_silo(0.003);
  PdeParams d;
  d.N = 4;
  d.closure = Closure::matrix;
  d.matrix.active_layer = 1.0;  // resolution 0.1
  const Problem p = make_problem(t, d);
  Stratigraphy s(p);
  std::vector<double> a = empty_silo(p), b = a;
  const int h = p.h_index(1), S = p.S_index(1);
  b[static_cast<std::size_t>(h)] = -0.5;  // eroded under the floor
  s.record(p, 0.0, a, 0.0, b);
  a = b;
  b[static_cast<std::size_t>(h)] = -0.45;  // a deposit still below 0, half up
  b[static_cast<std::size_t>(S)] = 0.025;
  s.record(p, 0.0, a, 0.0, b);
  a = b;
  b[static_cast<std::size_t>(h)] = -0.5 + 0.1;  // and another, all up, joining the thin layer
  b[static_cast<std::size_t>(S)] = 0.075;
  s.record(p, 0.0, a, 0.0, b);
  ASSERT_FALSE(s.cells()[1].empty());
  for (const Layer& l : s.cells()[1]) EXPECT_TRUE(std::isfinite(l.phi_up)) << l.top;
  const double phi = s.top_phi(1, -1);
  EXPECT_GE(phi, 0.5 - 1e-12);
  EXPECT_LE(phi, 1.0);
}

TEST(PdeMatrix, NewtonRefusesTheMatrix) {
  PdeParams d;
  d.closure = Closure::matrix;
  EXPECT_THROW(solve_steady(mixture_silo(0.003), d), std::invalid_argument);
}

}  // namespace
}  // namespace silofill::continuum::pde
