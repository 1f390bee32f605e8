// A whole silo: conservation for every effect combination and variant, the incremental support against a
// full bottom-up sweep, reproducibility, and thread independence of an ensemble.
#include "silofill/lattice/silo.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "silofill/lattice/ensemble.hpp"

namespace silofill::lattice {
namespace {

LatticeParams small() {
  LatticeParams p;
  p.columns = 24;
  p.Q = 0.4;
  p.particles = 1500;
  p.members = 3;
  return p;
}

void run(Silo& s, std::int64_t particles) {
  while (s.counters().injected < particles) s.step();
}

// The steady window's event counts are the counters at the end minus those after the window's first step,
// read here from a second silo of the same member stepped to that step (a silo is deterministic).
TEST(Silo, WindowCountersAreTheEventsOfTheSteadyWindow) {
  LatticeParams p = small();
  p.erosion_on = true;  // every counter the runners rules have, erosion's too
  p.erosion_release = ErosionRelease::run;
  const MemberProfiles m = run_member(p, 1);
  ASSERT_TRUE(m.steady);
  ASSERT_GT(m.steady_step, 0u);
  Silo s(p, 1);
  while (s.steps() < m.steady_step) s.step();
  const Counters at_start = s.counters();
  for (auto field : Counters::kFields) EXPECT_EQ(m.window_counters.*field, m.counters.*field - at_start.*field);
  EXPECT_GT(m.window_counters.injected, 0);
  EXPECT_LT(m.window_counters.injected, m.counters.injected);
  EXPECT_GT(m.window_counters.erosions, 0);
  EXPECT_GT(m.window_counters.runner_stops, 0);

  LatticeParams never = small();
  never.particles = 20;  // far too few to reach the far wall
  const MemberProfiles u = run_member(never, 0);
  ASSERT_FALSE(u.steady);
  for (auto field : Counters::kFields) EXPECT_EQ(u.window_counters.*field, 0);
}

// Counters add field by field: two members' events, each field distinct so that a field added into another
// or left out shows.
TEST(Silo, CountersAddEveryField) {
  Counters a, b;
  std::int64_t k = 1;
  for (auto field : Counters::kFields) {
    a.*field = k;
    b.*field = 1000 * k;
    ++k;
  }
  Counters sum = a;
  sum += b;
  k = 1;
  for (auto field : Counters::kFields) {
    EXPECT_EQ(sum.*field, 1001 * k);
    EXPECT_EQ((sum - b).*field, a.*field);
    ++k;
  }
}

TEST(Silo, ConservesParticlesForEveryEffectCombination) {
  for (int effects = 0; effects < 8; ++effects) {
    LatticeParams p = small();
    p.gravity_on = effects & 4;
    p.collisions_on = effects & 2;
    p.friction_on = effects & 1;
    Silo s(p, 0);
    for (int step = 0; step < 4000; ++step) s.step();
    EXPECT_NO_THROW(s.check_conservation()) << "effects=" << effects;
    EXPECT_EQ(s.particles_present() + s.counters().lost, s.counters().injected);
    // Without gravity the entry slot stays taken more often; every feed attempt is still accounted for.
    EXPECT_GT(s.counters().injected + s.counters().injection_blocked, 1000);
  }
}

TEST(Silo, ConservesParticlesForEveryVariant) {
  for (int v = 0; v < 128; ++v) {
    LatticeParams p = small();
    p.gravity_rule = v & 1 ? GravityRule::reflect : GravityRule::rotate;
    p.reflection = v & 2 ? Reflection::specular : Reflection::bounce_back;
    p.collision_set = v & 4 ? CollisionSet::all : CollisionSet::fhp1;
    p.stop_site = v & 8 ? StopSite::on_obstacle : StopSite::in_place;
    p.wall_support = v & 16 ? WallSupport::sides : WallSupport::floor;
    p.injection = v & 32 ? InjectionState::rest : InjectionState::sw_mover;
    p.rest_rule = v & 64 ? RestRule::exchange : RestRule::pass;
    Silo s(p, 0);
    run(s, 800);
    EXPECT_NO_THROW(s.check_conservation()) << "variant " << v;
    EXPECT_EQ(s.counters().lost, 0) << "variant " << v;
  }
}

// The bulk set kept incrementally equals what a full bottom-up sweep over the silo finds.
TEST(Silo, IncrementalSupportEqualsFullSweep) {
  for (Support support : {Support::one, Support::both}) {
    for (WallSupport walls : {WallSupport::floor, WallSupport::sides}) {
      LatticeParams p = small();
      p.support = support;
      p.wall_support = walls;
      Silo s(p, 1);
      run(s, 700);
      s.update_support();  // rest particles stopped during the last step are checked at the next one
      const Grid& g = s.grid();
      std::vector<char> bulk(static_cast<std::size_t>(g.index(-1, g.rows() + 1)), 0);
      auto is_bulk = [&](NodeIndex n) {
        if (g[n].is(kWall)) return walls == WallSupport::sides || g.row(n) == 0;
        return bulk[n] != 0;
      };
      for (int j = 1; j <= g.rows(); ++j)
        for (int i = 0; i < g.columns(); ++i) {
          const NodeIndex n = g.index(i, j);
          if (g[n].rest == 0) continue;
          const bool side = walls == WallSupport::sides && (g[g.neighbour(n, Direction::W)].is(kWall) ||
                                                            g[g.neighbour(n, Direction::E)].is(kWall));
          const bool sw = is_bulk(g.neighbour(n, Direction::SW)), se = is_bulk(g.neighbour(n, Direction::SE));
          bulk[n] = side || (support == Support::one ? (sw || se) : (sw && se));
        }
      int checked = 0;
      for (int j = 1; j <= g.rows(); ++j)
        for (int i = 0; i < g.columns(); ++i) {
          const NodeIndex n = g.index(i, j);
          if (g[n].rest == 0) continue;
          ASSERT_EQ(g[n].is(kBulk), bulk[n] != 0) << "node (" << i << ", " << j << ")";
          ++checked;
        }
      EXPECT_GT(checked, 200);
    }
  }
}

TEST(Silo, SameSeedSameHistoryOtherSeedOther) {
  LatticeParams p = small();
  Silo a(p, 0), b(p, 0), c(p, 1);
  run(a, 1000);
  run(b, 1000);
  run(c, 1000);
  EXPECT_EQ(a.top(), b.top());
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_NE(a.top(), c.top());
}

TEST(Silo, SwitchedOffEffectsDoNotAct) {
  LatticeParams p = small();
  p.collisions_on = false;
  Silo s(p, 0);
  run(s, 500);
  EXPECT_EQ(s.counters().elastic + s.counters().dissipative, 0);
  p = small();
  p.friction_on = false;
  Silo t(p, 0);
  run(t, 500);
  EXPECT_EQ(t.counters().friction_stops, 0);
  EXPECT_GT(t.counters().reflections, 0);
}

TEST(Ensemble, ThreadCountDoesNotChangeResults) {
  LatticeParams p = small();
  p.members = 4;
  const EnsembleProfiles one = run_ensemble(p, 1), two = run_ensemble(p, 2);
  ASSERT_EQ(one.h.size(), two.h.size());
  for (std::size_t b = 0; b < one.h.size(); ++b) {
    EXPECT_EQ(one.R[b], two.R[b]);
    EXPECT_EQ(one.J[b], two.J[b]);
    if (std::isfinite(one.h[b])) {
      EXPECT_EQ(one.h[b], two.h[b]);
    }
  }
  EXPECT_EQ(one.theta_rep, two.theta_rep);
  for (const MemberProfiles& m : one.members) EXPECT_TRUE(m.steady);
}

TEST(Ensemble, WindowedAngleOfAStraightLine) {
  std::vector<double> h;
  for (int b = 0; b < 30; ++b) h.push_back(1.5 * (b + 0.5));
  for (double t : windowed_angle(h, 5)) EXPECT_NEAR(t, std::atan(1.5), 1e-12);
}

}  // namespace
}  // namespace silofill::lattice
