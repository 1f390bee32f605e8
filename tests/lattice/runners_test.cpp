// Runners (ErosionRelease::run) and held loosened nodes (LooseNode::obstacle), physics.md §1.4.5 and
// lattice_params.hpp: the obstacle rule over every node state and runner subset, for one species and two;
// where a loosened node's grains start; maturing, by chance and by collision; a turning runner; whole silos
// with runners: a runner is always a mover, and the grains and species are conserved.
#include <gtest/gtest.h>

#include <bit>

#include "centre_node.hpp"
#include "silofill/lattice/effects/collisions.hpp"
#include "silofill/lattice/effects/erosion.hpp"
#include "silofill/lattice/effects/gravity.hpp"
#include "silofill/lattice/effects/obstacles.hpp"
#include "silofill/lattice/grid.hpp"
#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {
namespace {

LatticeParams runner_params(int v, bool mixture) {
  LatticeParams p;
  p.mu = 0.5;
  p.mu_wall = 0.5;
  p.erosion_on = true;
  p.erosion_release = ErosionRelease::run;
  p.erosion_mover = v & 1 ? ErosionMover::reflect : ErosionMover::pass;
  p.loose_node = v & 2 ? LooseNode::obstacle : LooseNode::open;
  p.reflection = v & 4 ? Reflection::specular : Reflection::bounce_back;
  p.rest_capacity = v & 8 ? 3 : 6;
  if (mixture) {
    p.two_species = true;
    p.Q_up = p.Q_dn = 0.5 * p.Q;
    p.mu_up = 0.7;
    p.mu_dn = 0.2;
  }
  return p;
}

// The centre node of centre_node.hpp, with `runners` (a subset of `movers`) marked.
NodeIndex setup(Grid& g, int movers, int up, int runners, int rest, int obstacles, int obstacles_up, int walls) {
  const NodeIndex c = testing::centre_node(g, movers, up, rest, obstacles, obstacles_up, walls);
  g[c].runners = static_cast<std::uint8_t>(runners);
  return c;
}

int count_particles(const Grid& g, NodeIndex c, bool up_only) {
  auto of = [&](const Node& n) {
    return up_only ? std::popcount(static_cast<unsigned>(n.movers_up)) + n.rest_up : n.particles();
  };
  int total = of(g[c]);
  for (int k = 0; k < 6; ++k) total += of(g[g.neighbour(c, k)]);
  return total;
}

// What must hold after the obstacle rule; empty if all does. `free_before`: the channels whose target was
// no obstacle before the rule (a target changes only when the mover aimed at it loosens it).
std::string check(const Grid& g, NodeIndex c, int runners, int free_before, int particles, int up,
                  bool held) {
  const Node& n = g[c];
  if (count_particles(g, c, false) != particles) return "particles not conserved";
  if (count_particles(g, c, true) != up) return "species not conserved";
  if ((n.runners & ~n.movers) != 0) return "a runner that is no mover";
  if (n.runners != (runners & free_before)) return "runners are not exactly those that met nothing";
  for (int k = 0; k < 6; ++k) {
    const Node& nb = g[g.neighbour(c, k)];
    if (nb.is(kLoose) && nb.is(kHeld) != held) return "kHeld does not follow loose_node";
    if (nb.is(kHeld) && !nb.obstacle()) return "a held node is no obstacle";
    if ((n.movers & (1 << k)) && nb.obstacle() && !(nb.is(kHeld) && !(free_before & (1 << k))))
      return "mover aimed at an obstacle";
  }
  if (n.particles() > kNodeCapacity) return "node above capacity";
  return "";
}

template <bool Mixture>
void every_state_with_runners() {
  Grid g(5, 5);
  std::int64_t states = 0, stops = 0;
  for (int v = 0; v < 16; ++v) {
    const LatticeParams p = runner_params(v, Mixture);
    const Rules rules(p);
    for (int movers = 0; movers < 64; ++movers)
      for (int runners = movers;; runners = (runners - 1) & movers) {
        const int up = Mixture ? (movers & ~runners) | (runners & 0x15) : 0;
        for (int rest = 0; rest + std::popcount(static_cast<unsigned>(movers)) <= kNodeCapacity; ++rest)
          for (int obstacles = 0; obstacles < 64; ++obstacles) {
            const int walls = (obstacles * 5 + v) & 63 & ~obstacles & 0x24;
            const NodeIndex c = setup(g, movers, up, runners, rest, obstacles, obstacles ^ up, walls);
            int free_before = 0;
            for (int k = 0; k < 6; ++k)
              if (!g[g.neighbour(c, k)].obstacle()) free_before |= 1 << k;
            const int particles = count_particles(g, c, false), ups = count_particles(g, c, true);
            Counters counters;
            Deposits deposits;
            deposits.resize(g.columns());
            std::vector<NodeIndex> loosened;
            RandomStream rng(11, static_cast<std::uint32_t>(v),
                             static_cast<std::uint32_t>(movers * 64 + runners),
                             static_cast<std::uint32_t>(obstacles * 8 + rest), Purpose::node_update);
            effects::resolve_obstacles<true, Mixture, true>(g, c, rng, rules, counters,
                                                            Mixture ? &deposits : nullptr, &loosened);
            const std::string f =
                check(g, c, runners, free_before, particles, ups, p.loose_node == LooseNode::obstacle);
            ASSERT_EQ(f, "") << "v=" << v << " movers=" << movers << " runners=" << runners
                             << " rest=" << rest << " obstacles=" << obstacles << " walls=" << walls;
            EXPECT_LE(counters.runner_stops, std::popcount(static_cast<unsigned>(runners & ~free_before)));
            stops += counters.runner_stops;
            ++states;
          }
        if (runners == 0) break;
      }
  }
  EXPECT_GT(states, 1'000'000);
  EXPECT_GT(stops, states / 8);  // runners meet obstacles often: the test is not vacuous
}

TEST(Runners, OneSpeciesObstacleRuleOverEveryStateAndRunnerSubset) { every_state_with_runners<false>(); }
TEST(Runners, TwoSpeciesObstacleRuleOverEveryStateAndRunnerSubset) { every_state_with_runners<true>(); }

// A runner meeting a static node stops whatever mu is; an ordinary mover at mu = 0 loosens it instead.
TEST(Runners, ARunnerStopsAtTheFirstObstacleWhateverMuIs) {
  Grid g(5, 5);
  LatticeParams p = runner_params(0, false);
  p.mu = 0.0;
  const Rules rules(p);
  for (bool runner : {false, true}) {
    const NodeIndex c = setup(g, 0b010000, 0, runner ? 0b010000 : 0, 0, 0b010000, 0, 0);  // SW, into bulk
    Counters counters;
    std::vector<NodeIndex> loosened;
    RandomStream rng(1, 0, 0, 0, Purpose::node_update);
    effects::resolve_obstacles<true, false, true>(g, c, rng, rules, counters, nullptr, &loosened);
    EXPECT_EQ(g[c].rest, runner ? 1 : 0);
    EXPECT_EQ(counters.runner_stops, runner ? 1 : 0);
    EXPECT_EQ(counters.erosions, runner ? 0 : 1);
  }
}

// The grains of a loosened node start as runners into open channels only, down (SW, SE) before sideways
// (W, E), as many as there are open channels; with erosion_release = fall no runner appears.
TEST(Runners, ALoosenedNodeReleasesRunnersDownFirstIntoOpenChannels) {
  LatticeParams p = runner_params(0, false);
  p.g_loose = 1.0;
  const Rules rules(p);
  LatticeParams q = p;
  q.erosion_release = ErosionRelease::fall;
  const Rules falls(q);
  constexpr std::uint8_t kDown = 0x30, kSide = 0x09;
  for (int bits = 0; bits < 16; ++bits) {
    const auto open = static_cast<std::uint8_t>((bits & 1) | ((bits & 2) << 2) | ((bits & 12) << 2));
    for (int rest = 1; rest <= kNodeCapacity; ++rest)
      for (std::uint32_t s = 0; s < 8; ++s) {
        Node n, m;
        n.rest = m.rest = static_cast<std::uint8_t>(rest);
        n.flags = m.flags = kLoose;
        RandomStream rng(5, s, static_cast<std::uint32_t>(bits), static_cast<std::uint32_t>(rest),
                         Purpose::node_update);
        effects::apply_gravity<false>(n, rng, nullptr, rules, open);
        const int released = std::min(rest, std::popcount(static_cast<unsigned>(open)));
        ASSERT_EQ(n.mover_count(), released) << "open=" << bits << " rest=" << rest;
        EXPECT_EQ(n.movers & ~open, 0);
        EXPECT_EQ(n.runners, n.movers);
        EXPECT_EQ(n.rest + n.mover_count(), rest);
        if (n.movers & kSide) {
          EXPECT_EQ(n.movers & kDown, open & kDown) << "sideways before down";
        }
        RandomStream rng2(5, s, static_cast<std::uint32_t>(bits), static_cast<std::uint32_t>(rest),
                          Purpose::node_update);
        effects::apply_gravity<false>(m, rng2, nullptr, falls, open);
        EXPECT_EQ(m.runners, 0);
        EXPECT_EQ(m.movers & kSide, 0);
      }
  }
}

// run_mature = 0 keeps every runner, 1 matures every one, 1/2 about half; a collision matures them all.
TEST(Runners, RunnersMatureByChanceAndByCollision) {
  for (double mature : {0.0, 0.5, 1.0}) {
    LatticeParams p = runner_params(0, false);
    p.run_mature = mature;
    const Rules rules(p);
    int kept = 0;
    for (std::uint32_t s = 0; s < 400; ++s) {
      Node n;
      n.movers = n.runners = 0b111;
      RandomStream rng(6, s, 0, 0, Purpose::node_update);
      effects::mature_runners(n, rng, rules);
      EXPECT_EQ(n.runners & ~0b111, 0);
      kept += std::popcount(static_cast<unsigned>(n.runners));
    }
    if (mature == 0.0) {
      EXPECT_EQ(kept, 1200);
    } else if (mature == 1.0) {
      EXPECT_EQ(kept, 0);
    } else {
      EXPECT_NEAR(kept, 600, 80);  // binomial(1200, 1/2): sd 17
    }
  }
  const Rules rules(runner_params(0, false));
  Counters counters;
  Node n;
  n.movers = n.runners = 0b001001;  // E and W: a head-on pair
  RandomStream rng(7, 0, 0, 0, Purpose::node_update);
  effects::apply_collisions<false>(n, rng, nullptr, rules, counters);
  EXPECT_EQ(counters.elastic + counters.dissipative, 1);
  EXPECT_EQ(n.runners, 0);
}

// Gravity turns a runner like any mover (W -> SW at g = 1), and it stays a runner.
TEST(Runners, ATurningRunnerStaysARunner) {
  LatticeParams p = runner_params(0, false);
  p.g = 1.0;
  const Rules rules(p);
  Node n;
  n.movers = n.runners = 0b001000;  // W
  RandomStream rng(8, 0, 0, 0, Purpose::node_update);
  effects::apply_gravity<false>(n, rng, nullptr, rules, 0x30);
  EXPECT_EQ(n.movers, 0b010000);
  EXPECT_EQ(n.runners, 0b010000);
}

// Whole silos with runners and held nodes: at every step a runner is a mover, nothing is lost, and each
// species is conserved; the runners do stop.
TEST(RunnersSilo, ARunnerIsAlwaysAMoverAndEverySpeciesIsConserved) {
  std::int64_t stops = 0;
  for (int v = 0; v < 8; ++v)
    for (bool mixture : {false, true}) {
      LatticeParams p = runner_params(v, mixture);
      p.columns = 24;
      p.Q = 0.4;
      if (mixture) p.Q_up = p.Q_dn = 0.2;
      p.mu = p.mu_up = 0.25;
      p.mu_dn = 0.15;
      p.g = 1.0;
      p.g_loose = 1.0;
      p.loose_until = LooseUntil::steps;
      p.loose_steps = 2;
      p.feed = v & 4 ? Feed::surface : Feed::drop;
      p.rest_fall = RestFall::free;
      Silo s(p, 0);
      while (s.counters().injected < 800 && s.steps() < 8000) {
        s.step();
        const Grid& g = s.grid();
        for (int j = 0; j <= g.rows(); ++j)
          for (int i = 0; i < g.columns(); ++i)
            if (const Node& n = g[g.index(i, j)]; (n.runners & ~n.movers) != 0)
              FAIL() << "variant " << v << ": a runner that is no mover at (" << i << ", " << j << ")";
      }
      ASSERT_NO_THROW(s.check_conservation()) << "variant " << v;
      EXPECT_EQ(s.counters().lost, 0) << "variant " << v;
      stops += s.counters().runner_stops;
    }
  EXPECT_GT(stops, 100);
}

}  // namespace
}  // namespace silofill::lattice
