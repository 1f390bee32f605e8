// A whole silo: conservation for every effect combination and variant, the incremental support against a
// full bottom-up sweep, reproducibility, thread independence of an ensemble, and the balances the profiles
// of the rolling layer and the fliers (observables.hpp) obey: exactly, the movers' count and x moment over
// the window; statistically, the mass balance J + JF = q x/L of the steady state.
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
  for (auto field : Counters::kFields)
    EXPECT_EQ(m.window_counters.*field, m.counters.*field - at_start.*field);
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
    EXPECT_EQ(one.R_moving[b], two.R_moving[b]);
    EXPECT_EQ(one.JF[b], two.JF[b]);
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

// The runners rules (the scenes' default rule set, lattice.rules = runners in scene/src/schema.cpp; the
// lattice's own defaults are the old model) on data/scenes/mono-small.toml's silo: L = 60, Q = 0.3,
// mu = 0.25, 24000 particles (6 L^2: into the steady state), fliers more than 3 rows above the top.
LatticeParams mono_small(int flight_rows) {
  LatticeParams p;
  p.columns = 60;
  p.Q = 0.3;
  p.particles = 24000;
  p.reflection = Reflection::bounce_back;
  p.g = 1.0;
  p.feed = Feed::surface;
  p.erosion_on = true;
  p.erosion_mover = ErosionMover::reflect;
  p.loose_until = LooseUntil::steps;
  p.loose_steps = 2;
  p.loose_node = LooseNode::obstacle;
  p.erosion_release = ErosionRelease::run;
  p.rest_fall = RestFall::free;
  p.steady_from = SteadyFrom::half;
  p.flight_rows = flight_rows;
  return p;
}

// The sum over the silo's particles of 2x, x = i + (j mod 2)/2 (physics.md 1.2): an integer.
std::int64_t doubled_moment(const Silo& s) {
  const Grid& g = s.grid();
  std::int64_t moment = 0;
  for (int j = 1; j <= g.rows(); ++j)
    for (int i = 0; i < g.columns(); ++i)
      moment += std::int64_t{g[g.index(i, j)].particles()} * (2 * i + (j & 1));
  return moment;
}

// One member's profiles, stepped as run_member steps it, with the books of its steady window kept beside
// the recorder: the movers streamed, the change of the particles' doubled x moment, and the doubled moment
// the feed brought in (Feed::surface: a grain enters on the node above the pouring column's top).
struct Books {
  MemberProfiles m;
  std::int64_t moves = 0, moment_change = 0, fed_moment = 0;
};

Books books_of(const LatticeParams& p, std::uint32_t member) {
  const std::uint32_t first = run_member(p, member).steady_step;  // a member is deterministic: its window
  Books b;
  if (first < 2) {
    ADD_FAILURE() << "member " << member << " never steady";
    return b;
  }
  Silo s(p, member);
  ProfileRecorder recorder(p);
  const int pouring = p.columns - 1;
  std::int64_t before = 0;
  while (s.counters().injected < p.particles) {
    const int entry_row = s.top()[static_cast<std::size_t>(pouring)] + 1;
    const Counters was = s.counters();
    if (s.steps() + 1 == first) before = doubled_moment(s);
    s.step();
    recorder.observe(s);
    if (s.steps() < first) continue;
    b.moves += s.counters().moves - was.moves;
    b.fed_moment += (s.counters().injected - was.injected) * (2 * pouring + (entry_row & 1));
  }
  b.m = recorder.finish(s);
  b.moment_change = doubled_moment(s) - before;
  EXPECT_EQ(b.m.steady_step, first);
  EXPECT_EQ(s.counters().lost, 0);
  return b;
}

// A profile's window total (its per-step mean times the window's steps), in halves: exactly the integer
// the recorder added up (velocities are multiples of 1/2).
std::int64_t window_halves(const MemberProfiles& m, const std::vector<double>& profile) {
  std::int64_t total = 0;
  for (double v : profile) total += std::llround(2.0 * v * static_cast<double>(m.window_steps));
  return total;
}

// R_moving is the movers among R's particles, each mover's leftward velocity is at most 1, and the fliers
// are what flight_rows makes them: none without it.
TEST(Profiles, MoversArePartOfRAndCarryAtMostOneEach) {
  for (int flight : {0, 3}) {
    for (std::uint32_t member : {0u, 1u}) {
      const MemberProfiles m = run_member(mono_small(flight), member);
      ASSERT_TRUE(m.steady);
      ASSERT_EQ(m.R_moving.size(), m.R.size());
      ASSERT_EQ(m.JF.size(), m.R.size());
      bool fewer = false, flying = false;
      for (std::size_t b = 0; b < m.R.size(); ++b) {
        EXPECT_LE(m.R_moving[b], m.R[b]) << "flight_rows " << flight << ", column " << b;
        EXPECT_LE(std::abs(m.J[b]), m.R_moving[b]) << "flight_rows " << flight << ", column " << b;
        EXPECT_LE(std::abs(m.JF[b]), m.F[b]) << "flight_rows " << flight << ", column " << b;
        fewer = fewer || m.R_moving[b] < m.R[b];
        flying = flying || m.JF[b] != 0.0;
        if (flight == 0) {
          EXPECT_EQ(m.JF[b], 0.0) << "column " << b;
          EXPECT_EQ(m.F[b], 0.0) << "column " << b;
        }
      }
      EXPECT_TRUE(fewer) << "R holds rest particles too";
      EXPECT_EQ(flying, flight > 0);
    }
  }
}

// Exact books of the window. Streaming is the last sub-rule of a step, so after it each mover's direction
// is the bond it has just moved along: the leftward velocities summed over every mover (J + JF over all
// columns) are the step's leftward shift of the particles' x moment, and nothing else moves a grain under
// these rules but the feed. Without a free-flight class R_moving counts every mover: the streamed moves.
TEST(Profiles, LeftwardFluxIsTheMomentTheMoversCarryAway) {
  for (int flight : {0, 3}) {
    const Books b = books_of(mono_small(flight), 2);
    ASSERT_GT(b.m.window_steps, 0);
    EXPECT_EQ(window_halves(b.m, b.m.J) + window_halves(b.m, b.m.JF), -(b.moment_change - b.fed_moment))
        << "flight_rows " << flight;
    const std::int64_t moving = window_halves(b.m, b.m.R_moving) / 2;
    if (flight == 0)
      EXPECT_EQ(moving, b.moves);
    else
      EXPECT_LT(moving, b.moves);  // the fliers' movers are not in R
  }
}

// The mass balance of the steady state: what crosses x leftward per step is what the pile grows by in
// [0, x), q x/L for a pile that keeps its shape, with q the grains actually fed per step (the entry slot is
// taken for about 15 % of the feed attempts here: q ~ 0.255 for Q = 0.3). Measured per member over the
// columns [0.75 L, 0.85 L) as the mean of (J + JF)/(q x/L); the members are independent, so their mean lies
// within t(n - 1, 0.9995) standard errors of 1 but with probability 0.001 (two-sided Student t). The band is
// statistical: a systematic deviation smaller than it is not tested. One is known: J attributes a mover's
// step to the column it arrives in, half a step downstream of the step's middle, so J(x) reads the flux a
// fraction of a column upstream (here +0.5..1 % against the particles counted into [0, x); attributed to the
// departure column instead, -0.7 %), below this band of about 1 %. The rolling layer alone carries only
// part of the balance (the fliers the rest): J by itself lies far outside the band.
TEST(Profiles, NonBulkFluxIsTheFeedLeftOfXInTheSteadyState) {
  const LatticeParams p = mono_small(3);
  const int first = static_cast<int>(0.75 * p.columns), last = static_cast<int>(0.85 * p.columns);
  std::vector<double> all, rolling;
  for (std::uint32_t member = 0; member < 6; ++member) {
    const MemberProfiles m = run_member(p, member);
    ASSERT_TRUE(m.steady);
    // window_counters start after the window's first step: they cover window_steps - 1 steps.
    const double q =
        static_cast<double>(m.window_counters.injected) / static_cast<double>(m.window_steps - 1);
    double with_fliers = 0, without = 0;
    for (int b = first; b < last; ++b) {
      const auto c = static_cast<std::size_t>(b);
      const double expected = q * (b + 0.5) / p.columns;
      with_fliers += (m.J[c] + m.JF[c]) / expected;
      without += m.J[c] / expected;
    }
    all.push_back(with_fliers / (last - first));
    rolling.push_back(without / (last - first));
  }
  constexpr double kStudentT5 = 6.869;  // t(5, 0.9995): six members
  const Estimate a = estimate_of(all), r = estimate_of(rolling);
  EXPECT_LE(std::abs(a.mean - 1.0), kStudentT5 * a.err) << "(J + JF)/(q x/L) = " << a.mean << " +- " << a.err;
  EXPECT_GT(std::abs(r.mean - 1.0), kStudentT5 * r.err) << "J/(q x/L) = " << r.mean << " +- " << r.err;
}

}  // namespace
}  // namespace silofill::lattice
