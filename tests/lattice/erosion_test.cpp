// Erosion and the rules that came with it (physics.md §1.4.5): the obstacle rule with erosion over every node
// state, for one species and two, under every erosion variant; what a loosened node is; the rest fall that
// never aims at an obstacle; the sliding reflection; and whole silos with erosion: conservation per species,
// the record of what is bulk, the incremental support, reproducibility and thread independence, and an
// erosion that is off changing nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <numeric>

#include "bulk_record.hpp"
#include "centre_node.hpp"
#include "silofill/lattice/effects/gravity.hpp"
#include "silofill/lattice/effects/obstacles.hpp"
#include "silofill/lattice/ensemble.hpp"
#include "silofill/lattice/grid.hpp"
#include "silofill/lattice/observables.hpp"
#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {
namespace {

constexpr std::uint8_t kStatic = kBulk | kConnected;

NodeIndex setup(Grid& g, int movers, int up, int rest, int obstacles, int obstacles_up, int walls = 0) {
  return testing::centre_node(g, movers, up, rest, obstacles, obstacles_up, walls);
}

LatticeParams erosion_variant(int v, bool mixture) {
  LatticeParams p;
  p.mu = 0.5;
  p.mu_wall = 0.5;
  p.erosion_on = true;
  p.erosion_mover = v & 1 ? ErosionMover::reflect : ErosionMover::pass;
  p.erosion_reach = v & 2 ? ErosionReach::exposed : ErosionReach::any;
  p.stop_site = v & 4 ? StopSite::on_obstacle : StopSite::in_place;
  p.loose_until = v & 8 ? LooseUntil::stop : LooseUntil::steps;
  p.reflection = v & 16 ? Reflection::slide : (v & 32 ? Reflection::specular : Reflection::bounce_back);
  if (mixture) {
    p.two_species = true;
    p.Q_up = p.Q_dn = 0.5 * p.Q;
    p.mu_up = 0.7;
    p.mu_dn = 0.2;
    p.mu_up_dn = 0.4;
    p.mu_dn_up = 0.9;
  }
  return p;
}

struct Before {
  int particles = 0, up = 0;
  std::array<std::uint8_t, 6> flags{}, rest{};
};

Before before_of(const Grid& g, NodeIndex c) {
  Before b;
  b.particles = g[c].particles();
  b.up = std::popcount(static_cast<unsigned>(g[c].movers_up)) + g[c].rest_up;
  for (int k = 0; k < 6; ++k) {
    const Node& nb = g[g.neighbour(c, k)];
    b.particles += nb.particles();
    b.up += std::popcount(static_cast<unsigned>(nb.movers_up)) + nb.rest_up;
    b.flags[static_cast<std::size_t>(k)] = nb.flags;
    b.rest[static_cast<std::size_t>(k)] = nb.rest;
  }
  return b;
}

// What must hold after the obstacle rule with erosion; empty if all does.
// `deposited` < 0: no record of the bulk (one species).
std::string check(const Grid& g, NodeIndex c, const Before& b, const std::vector<NodeIndex>& loosened,
                  std::int64_t erosions, std::int64_t deposited) {
  int particles = g[c].particles(), up = std::popcount(static_cast<unsigned>(g[c].movers_up)) + g[c].rest_up;
  std::int64_t expected_deposit = 0;
  for (int k = 0; k < 6; ++k) {
    const NodeIndex m = g.neighbour(c, k);
    const Node& nb = g[m];
    particles += nb.particles();
    up += std::popcount(static_cast<unsigned>(nb.movers_up)) + nb.rest_up;
    const std::uint8_t was = b.flags[static_cast<std::size_t>(k)];
    const bool listed = std::find(loosened.begin(), loosened.end(), m) != loosened.end();
    if (listed != nb.is(kLoose)) return "loosened list and kLoose disagree";
    if (nb.is(kLoose) && (nb.flags & kStatic) != 0) return "a loosened node is still static";
    if (nb.is(kLoose) && (was & kWall) != 0) return "the vessel was loosened";
    if (nb.is(kLoose) && (was & kStatic) == 0) return "a node that was not static was loosened";
    if ((was & kWall) != 0 && nb.flags != was) return "a vessel node changed";
    if ((g[c].movers & (1 << k)) && nb.obstacle()) return "mover aimed at an obstacle";
    if (nb.particles() > kNodeCapacity) return "neighbour above capacity";
    if ((was & kWall) == 0)
      expected_deposit +=
          (nb.is(kBulk) ? nb.rest : 0) - ((was & kBulk) ? b.rest[static_cast<std::size_t>(k)] : 0);
  }
  if (particles != b.particles) return "particles not conserved";
  if (up != b.up) return "species not conserved";
  if (g[c].particles() > kNodeCapacity) return "node above capacity";
  if (static_cast<std::int64_t>(loosened.size()) != erosions) return "erosions not counted";
  if (deposited >= 0 && deposited != expected_deposit) return "what is bulk is not recorded";
  return "";
}

template <bool Mixture>
void every_state_with_erosion() {
  Grid g(5, 5);
  std::int64_t states = 0, erosions = 0;
  for (int v = 0; v < 48; ++v) {
    if ((v & 16) && (v & 32)) continue;
    const Rules rules(erosion_variant(v, Mixture));
    for (int movers = 0; movers < 64; ++movers)
      for (int up = Mixture ? movers : 0;; up = (up - 1) & movers) {
        for (int rest = 0; rest + std::popcount(static_cast<unsigned>(movers)) <= kNodeCapacity; ++rest)
          for (int obstacles = 0; obstacles < 64; ++obstacles) {
            const int walls = (obstacles * 7 + v) & 63 & ~obstacles & (v & 1 ? 0x30 : 0x0c);
            const NodeIndex c = setup(g, movers, up, rest, obstacles, Mixture ? (obstacles ^ up) : 0, walls);
            const Before b = before_of(g, c);
            Counters counters;
            Deposits deposits;
            deposits.resize(g.columns());
            std::vector<NodeIndex> loosened;
            RandomStream rng(9, static_cast<std::uint32_t>(v), static_cast<std::uint32_t>(movers * 64 + up),
                             static_cast<std::uint32_t>(obstacles * 8 + rest), Purpose::node_update);
            effects::resolve_obstacles<true, Mixture, true>(g, c, rng, rules, counters,
                                                            Mixture ? &deposits : nullptr, &loosened);
            const std::int64_t deposited =
                Mixture ? std::accumulate(deposits.total.begin(), deposits.total.end(), std::int64_t{0}) : -1;
            const std::string f = check(g, c, b, loosened, counters.erosions, deposited);
            ASSERT_EQ(f, "") << "v=" << v << " movers=" << movers << " up=" << up << " rest=" << rest
                             << " obstacles=" << obstacles << " walls=" << walls;
            erosions += counters.erosions;
            ++states;
          }
        if (up == 0) break;
      }
  }
  EXPECT_GT(states, Mixture ? 3'000'000 : 500'000);
  EXPECT_GT(erosions, states / 4);  // mu = 0.5 and many contacts: erosion acts, the test is not vacuous
}

TEST(Erosion, OneSpeciesObstacleRuleOverEveryStateAndVariant) { every_state_with_erosion<false>(); }
TEST(Erosion, TwoSpeciesObstacleRuleOverEveryStateAndVariant) { every_state_with_erosion<true>(); }

// mu = 0 on a bulk neighbour: the mover always loosens it; with `pass` it goes on into the loosened node,
// with `reflect` it is reflected. mu = 1: it stops, nothing is loosened.
TEST(Erosion, WhatTheMoverDoesAtAnErodedNode) {
  Grid g(5, 5);
  for (ErosionMover mover : {ErosionMover::pass, ErosionMover::reflect})
    for (double mu : {0.0, 1.0}) {
      LatticeParams p = erosion_variant(0, false);
      p.erosion_mover = mover;
      p.mu = mu;
      const Rules rules(p);
      Counters counters;
      std::vector<NodeIndex> loosened;
      const NodeIndex c = setup(g, 0b010000, 0, 0, 0b010000, 0);  // a SW mover, its SW neighbour bulk
      RandomStream rng(1, 0, 0, 0, Purpose::node_update);
      effects::resolve_obstacles<true, false, true>(g, c, rng, rules, counters, nullptr, &loosened);
      const Node& sw = g[g.neighbour(c, Direction::SW)];
      if (mu == 1.0) {
        EXPECT_EQ(counters.erosions, 0);
        EXPECT_EQ(g[c].rest, 1);
        EXPECT_TRUE(sw.is(kBulk));
        continue;
      }
      EXPECT_EQ(counters.erosions, 1);
      EXPECT_TRUE(sw.is(kLoose));
      EXPECT_FALSE(sw.obstacle());
      EXPECT_EQ(g[c].movers, mover == ErosionMover::pass ? 0b010000 : 0b000010);  // on SW, or back NE
    }
}

// ErosionReach::exposed loosens a static node only when no static grain rests on it (NW, NE not static).
TEST(Erosion, ExposedReachSparesANodeThatCarriesTheBulk) {
  Grid g(5, 5);
  LatticeParams p = erosion_variant(2, false);
  p.mu = 0.0;
  const Rules rules(p);
  for (bool covered : {false, true}) {
    const NodeIndex c = setup(g, 0b000001, 0, 0, 0b000001, 0);  // an E mover, its E neighbour bulk
    const NodeIndex e = g.neighbour(c, Direction::E);
    if (covered) {
      Node& above = g[g.neighbour(e, Direction::NE)];
      above.rest = 1;
      above.flags = kStatic;
    }
    Counters counters;
    std::vector<NodeIndex> loosened;
    RandomStream rng(1, 0, 0, 0, Purpose::node_update);
    effects::resolve_obstacles<true, false, true>(g, c, rng, rules, counters, nullptr, &loosened);
    EXPECT_EQ(counters.erosions, covered ? 0 : 1);
    EXPECT_EQ(g[e].is(kBulk), covered);
  }
}

// RestFall::free: a falling rest particle takes only a lower channel whose neighbour is not an obstacle; with
// both lower neighbours static it stays at rest. RestFall::random takes either, and the obstacle rule
// decides.
TEST(Erosion, FreeRestFallNeverAimsAtAnObstacle) {
  LatticeParams p;
  p.g = 1.0;
  p.rest_fall = RestFall::free;
  const Rules rules(p);
  for (std::uint8_t open : {std::uint8_t{0}, std::uint8_t{0x10}, std::uint8_t{0x20}, std::uint8_t{0x30}})
    for (std::uint32_t s = 0; s < 20; ++s) {
      Node n;
      n.rest = 2;
      RandomStream rng(4, s, 0, 0, Purpose::node_update);
      effects::apply_gravity<false>(n, rng, nullptr, rules, open);
      EXPECT_EQ(n.movers & ~open, 0) << "open=" << int(open);
      EXPECT_EQ(n.rest + n.mover_count(), 2);
      EXPECT_EQ(n.mover_count(), std::popcount(static_cast<unsigned>(open)));
    }
}

// g_loose: the rest particles of a loosened node restart with g_loose, every other unsupported rest particle
// with g_rest; unset, g_loose is g_rest.
TEST(Erosion, ALoosenedNodeRestartsWithGLoose) {
  LatticeParams p;
  p.g = 1.0;
  p.g_rest = 0.0;
  p.g_loose = 1.0;
  const Rules rules(p);
  const Rules unset([] {
    LatticeParams q;
    q.g_rest = 0.0;
    return q;
  }());
  for (std::uint32_t s = 0; s < 20; ++s)
    for (bool loose : {false, true}) {
      Node n, m;
      n.rest = m.rest = 2;
      if (loose) n.flags = m.flags = kLoose;
      RandomStream rng(4, s, 0, 0, Purpose::node_update), rng2(4, s, 0, 0, Purpose::node_update);
      effects::apply_gravity<false>(n, rng, nullptr, rules, 0x30);
      effects::apply_gravity<false>(m, rng2, nullptr, unset, 0x30);
      EXPECT_EQ(n.mover_count(), loose ? 2 : 0) << "seed " << s;
      EXPECT_EQ(n.rest + n.mover_count(), 2);
      EXPECT_EQ(m.mover_count(), 0) << "g_loose unset follows g_rest = 0";
    }
}

// Reflection::slide turns a mover by 60 degrees to either side: a SW mover into bulk below leaves W or SE
// (both occur), never straight back.
TEST(Erosion, SlideTurnsBySixtyDegreesEitherWay) {
  Grid g(5, 5);
  LatticeParams p;
  p.mu = 0.0;
  p.reflection = Reflection::slide;
  const Rules rules(p);
  int w = 0, se = 0;
  for (std::uint32_t s = 0; s < 200; ++s) {
    const NodeIndex c = setup(g, 0b010000, 0, 0, 0b010000, 0);
    Counters counters;
    RandomStream rng(2, s, 0, 0, Purpose::node_update);
    effects::resolve_obstacles<true, false>(g, c, rng, rules, counters, nullptr);
    w += g[c].movers == 0b001000;
    se += g[c].movers == 0b100000;
  }
  EXPECT_EQ(w + se, 200);
  EXPECT_GT(w, 60);  // each with probability 1/2: 100 +- 7
  EXPECT_GT(se, 60);
}

LatticeParams small_silo(int v, bool mixture) {
  LatticeParams p = erosion_variant(v, mixture);
  p.columns = 24;
  p.Q = 0.4;
  if (mixture) p.Q_up = p.Q_dn = 0.2;
  p.mu = p.mu_up = 0.3;
  p.mu_dn = 0.12;
  p.mu_up_dn = p.mu_dn_up = std::numeric_limits<double>::quiet_NaN();
  p.particles = 1200;
  p.members = 3;
  p.loose_steps = 1 + v % 3;
  if (v & 32) p.loose_until = LooseUntil::sweep;
  p.erosion_spread = v & 64 ? ErosionSpread::none : ErosionSpread::unsupported;
  p.support = v & 128 ? Support::both : Support::one;
  p.wall_support = v & 256 ? WallSupport::below : (v & 512 ? WallSupport::sides : WallSupport::floor);
  p.rest_fall = v & 1024 ? RestFall::free : RestFall::random;
  p.feed = v & 2048 ? Feed::surface : Feed::drop;
  p.g_rest = v & 4096 ? 0.05 : p.g;
  if (v % 7 == 3) p.g_loose = 0.3;
  if (v % 5 == 2) p.erosion_release = ErosionRelease::run;
  if (v % 3 == 1) p.loose_node = LooseNode::obstacle;
  return p;
}

// Feeds `particles`, or stops after a bound of steps (a variant whose entry slot stays taken feeds fewer).
void run(Silo& s, std::int64_t particles) {
  while (s.counters().injected < particles && s.steps() < 6 * particles) s.step();
}

// A sample of the erosion variant space (13 switches, g_loose, the release and the loosened node; every value
// of each appears many times).
std::vector<int> silo_variants() {
  std::vector<int> vs;
  for (int v = 0; v < 8192; v += 97) vs.push_back(v);
  return vs;
}

TEST(ErosionSilo, ConservesEachSpeciesAndRecordsTheBulkForEveryVariant) {
  std::int64_t erosions = 0, unsupported = 0;
  for (int v : silo_variants())
    for (bool mixture : {false, true}) {
      Silo s(small_silo(v, mixture), 0);
      run(s, 600);
      ASSERT_NO_THROW(s.check_conservation()) << "variant " << v;
      EXPECT_EQ(s.counters().lost, 0) << "variant " << v;
      if (mixture) testing::expect_deposits_are_the_bulk(s, "variant " + std::to_string(v));
      erosions += s.counters().erosions;
      unsupported += s.counters().unsupported;
    }
  EXPECT_GT(erosions, 1000);
  EXPECT_GT(unsupported, 0);
}

// The bulk kept incrementally, with erosion taking nodes out of it, equals a full bottom-up sweep over the
// silo in which a loosened node supports nothing and is not bulk.
TEST(ErosionSilo, IncrementalSupportEqualsFullSweep) {
  int checked = 0;
  for (int v : silo_variants()) {
    LatticeParams p = small_silo(v, false);
    if (p.erosion_spread != ErosionSpread::unsupported) continue;
    Silo s(p, 1);
    run(s, 500);
    s.expire_loose();
    s.update_support();
    const Grid& g = s.grid();
    std::vector<char> bulk(static_cast<std::size_t>(g.index(-1, g.rows() + 1)), 0);
    auto is_bulk = [&](NodeIndex n, bool side_wall) {
      if (g[n].is(kWall))
        return g.row(n) == 0 || p.wall_support == WallSupport::sides ||
               (p.wall_support == WallSupport::below && side_wall);
      return bulk[n] != 0;
    };
    for (int j = 1; j <= g.rows(); ++j)
      for (int i = 0; i < g.columns(); ++i) {
        const NodeIndex n = g.index(i, j);
        if (g[n].rest == 0 || g[n].is(kLoose)) continue;
        const bool side =
            p.wall_support == WallSupport::sides &&
            (g[g.neighbour(n, Direction::W)].is(kWall) || g[g.neighbour(n, Direction::E)].is(kWall));
        const NodeIndex a = g.neighbour(n, Direction::SW), b = g.neighbour(n, Direction::SE);
        const bool sw = is_bulk(a, g.row(a) > 0), se = is_bulk(b, g.row(b) > 0);
        bulk[n] = side || (p.support == Support::one ? (sw || se) : (sw && se));
      }
    for (int j = 1; j <= g.rows(); ++j)
      for (int i = 0; i < g.columns(); ++i) {
        const NodeIndex n = g.index(i, j);
        if (g[n].rest == 0) continue;
        ASSERT_EQ(g[n].is(kBulk), bulk[n] != 0) << "variant " << v << " node (" << i << ", " << j << ")";
        ++checked;
      }
  }
  EXPECT_GT(checked, 5000);
}

TEST(ErosionSilo, SameSeedSameHistoryAndThreadCountChangesNothing) {
  LatticeParams p = small_silo(2048 + 1024 + 128 + 256, true);
  Silo a(p, 0), b(p, 0);
  run(a, 900);
  run(b, 900);
  EXPECT_EQ(a.top(), b.top());
  EXPECT_EQ(a.counters().erosions, b.counters().erosions);
  EXPECT_GT(a.counters().erosions, 0);
  p.members = 4;
  const EnsembleProfiles one = run_ensemble(p, 1), two = run_ensemble(p, 2);
  ASSERT_EQ(one.R.size(), two.R.size());
  for (std::size_t x = 0; x < one.R.size(); ++x) {
    EXPECT_EQ(one.R[x], two.R[x]);
    EXPECT_EQ(one.species.R_up[x], two.species.R_up[x]);
  }
}

// A pile that erosion keeps fluid (loosened nodes stay loose until a grain stops on them, and most contacts
// erode at mu = 0.3): nothing stays bulk, the grains fill the pouring corner and the entry slot stays taken.
// The member stops with a message instead of running for ever.
TEST(ErosionSilo, AMemberThatStopsTakingGrainsStopsWithAMessage) {
  LatticeParams p = small_silo(2048 + 1024 + 128 + 256 + 8, true);
  p.particles = 5000;
  ASSERT_EQ(p.loose_until, LooseUntil::stop);
  try {
    run_member(p, 0, false);
    FAIL() << "the member ended";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("makes no progress"), std::string::npos) << e.what();
  }
}

// Erosion off: the erosion variants are not read — the history is that of the model without erosion.
TEST(ErosionSilo, ErosionOffIgnoresItsVariants) {
  LatticeParams off;
  off.columns = 24;
  off.Q = 0.4;
  LatticeParams other = off;
  other.erosion_mover = ErosionMover::reflect;
  other.loose_until = LooseUntil::sweep;
  other.erosion_spread = ErosionSpread::none;
  other.erosion_reach = ErosionReach::exposed;
  Silo a(off, 0), b(other, 0);
  run(a, 1000);
  run(b, 1000);
  EXPECT_EQ(a.top(), b.top());
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(a.counters().erosions, 0);
  EXPECT_EQ(b.counters().erosions, 0);
}

}  // namespace
}  // namespace silofill::lattice
