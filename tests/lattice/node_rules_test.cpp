// The per-node rules (gravity, collisions, the mover-rest rule, obstacles) over every node state: each mover
// mask, each rest count the capacity allows, connected or not, each pattern of obstacle neighbours, both
// species mixes, several random streams and every variant that changes a table.
#include <gtest/gtest.h>

#include <bit>

#include "silofill/lattice/collision_table.hpp"
#include "silofill/lattice/effects/collisions.hpp"
#include "silofill/lattice/effects/gravity.hpp"
#include "silofill/lattice/effects/obstacles.hpp"
#include "silofill/lattice/grid.hpp"

namespace silofill::lattice {
namespace {

struct Totals {
  int particles = 0, up = 0;
};

Totals totals(const Grid& g, NodeIndex centre) {
  Totals t;
  for (NodeIndex n : {centre, g.neighbour(centre, 0), g.neighbour(centre, 1), g.neighbour(centre, 2),
                      g.neighbour(centre, 3), g.neighbour(centre, 4), g.neighbour(centre, 5)}) {
    t.particles += g[n].particles();
    t.up += std::popcount(static_cast<unsigned>(g[n].movers_up)) + g[n].rest_up;
  }
  return t;
}

// Sets up the centre node (2, 2) of a small grid with the given state and obstacle neighbours.
NodeIndex setup(Grid& g, int movers, int rest, bool connected, int obstacles, int species) {
  const NodeIndex c = g.index(2, 2);
  for (int k = 0; k < 6; ++k) {
    Node& nb = g[g.neighbour(c, k)];
    nb = Node{};
    if (obstacles & (1 << k)) {
      nb.rest = 1;
      nb.flags = kBulk | kConnected;
    }
  }
  Node& n = g[c];
  n = Node{};
  n.movers = static_cast<std::uint8_t>(movers);
  n.movers_up = static_cast<std::uint8_t>(movers & species);
  n.rest = static_cast<std::uint8_t>(rest);
  n.rest_up = static_cast<std::uint8_t>(species & 1 ? rest / 2 : 0);
  if (connected) n.flags = kConnected;
  return c;
}

LatticeParams variant(int v) {
  LatticeParams p;
  p.g = 0.5;
  p.epsilon = 0.5;
  p.mu = 0.5;
  p.mu_wall = 0.5;
  p.gravity_rule = v & 1 ? GravityRule::reflect : GravityRule::rotate;
  p.reflection = v & 2 ? Reflection::specular : Reflection::bounce_back;
  p.collision_set = v & 4 ? CollisionSet::all : CollisionSet::fhp1;
  p.stop_site = v & 8 ? StopSite::on_obstacle : StopSite::in_place;
  p.rest_rule = v & 16 ? RestRule::exchange : RestRule::pass;
  return p;
}

TEST(NodeRules, ConserveParticlesSpeciesAndCapacityOverEveryState) {
  Grid g(5, 5);
  std::int64_t states = 0;
  for (int v = 0; v < 32; ++v) {
    const Rules rules(variant(v));
    Counters counters;
    for (int movers = 0; movers < 64; ++movers)
      for (int rest = 0; rest + std::popcount(static_cast<unsigned>(movers)) <= kNodeCapacity; ++rest)
        for (int connected = 0; connected < 2; ++connected)
          for (int obstacles = 0; obstacles < 64; ++obstacles)
            for (int stream = 0; stream < 2; ++stream) {
              const int species = (movers * 7 + obstacles + stream) & 0x3f;
              const NodeIndex c = setup(g, movers, rest, connected, obstacles, species);
              const Totals before = totals(g, c);
              RandomStream rng(42, static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(movers),
                               static_cast<std::uint32_t>(obstacles * 64 + rest), Purpose::node_update);
              effects::apply_gravity(g[c], rng, rules);
              effects::apply_collisions(g[c], rng, rules, counters);
              effects::apply_rest_rule(g[c], rng, rules);
              effects::resolve_obstacles<true>(g, c, rng, rules, counters);
              const Totals after = totals(g, c);
              ASSERT_EQ(after.particles, before.particles)
                  << "v=" << v << " movers=" << movers << " rest=" << rest;
              ASSERT_EQ(after.up, before.up) << "species not conserved";
              ASSERT_LE(g[c].particles(), kNodeCapacity);
              ASSERT_EQ(g[c].movers_up & ~g[c].movers, 0);
              ASSERT_LE(g[c].rest_up, g[c].rest);
              for (int k = 0; k < 6; ++k) {
                if (g[c].movers & (1 << k)) {
                  ASSERT_FALSE(g[g.neighbour(c, k)].obstacle()) << "mover aimed at an obstacle";
                }
              }
              for (int k = 0; k < 6; ++k) ASSERT_LE(g[g.neighbour(c, k)].particles(), kNodeCapacity);
              ++states;
            }
  }
  EXPECT_GT(states, 1'000'000);
}

// Without gravity and obstacles, collisions and the mover-rest rule conserve the movers' momentum exactly
// (dissipation stops only zero-momentum groups).
TEST(NodeRules, CollisionsConserveMomentumOverEveryState) {
  Grid g(5, 5);
  for (int v = 0; v < 32; ++v) {
    const Rules rules(variant(v));
    Counters counters;
    for (int movers = 0; movers < 64; ++movers)
      for (int rest = 0; rest + std::popcount(static_cast<unsigned>(movers)) <= kNodeCapacity; ++rest)
        for (int stream = 0; stream < 8; ++stream) {
          const NodeIndex c = setup(g, movers, rest, false, 0, movers ^ stream);
          const Momentum before = momentum_of(g[c].movers);
          RandomStream rng(7, static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(movers),
                           static_cast<std::uint32_t>(rest), Purpose::node_update);
          effects::apply_collisions(g[c], rng, rules, counters);
          effects::apply_rest_rule(g[c], rng, rules);
          effects::resolve_obstacles<true>(g, c, rng, rules, counters);  // no obstacles: must change nothing
          ASSERT_EQ(momentum_of(g[c].movers), before)
              << "v=" << v << " movers=" << movers << " rest=" << rest;
        }
    EXPECT_GT(counters.elastic, 0);
    EXPECT_GT(counters.dissipative, 0);
  }
}

TEST(NodeRules, FrictionOffNeverStopsAtAnObstacleWithRoomToReflect) {
  Grid g(5, 5);
  LatticeParams p = variant(0);
  p.mu = 1.0;  // would always stop, but the friction effect is compiled out
  const Rules rules(p);
  Counters counters;
  const NodeIndex c = setup(g, 0b010000, 0, false, 0b010000, 0);  // a SW mover, SW neighbour bulk
  RandomStream rng(1, 0, 0, 0, Purpose::node_update);
  effects::resolve_obstacles<false>(g, c, rng, rules, counters);
  EXPECT_EQ(g[c].rest, 0);
  EXPECT_EQ(g[c].movers, 0b000010);  // bounced back to NE
  EXPECT_EQ(counters.friction_stops, 0);
}

TEST(NodeRules, SpecularReflectionFlipsTheVerticalComponent) {
  Grid g(5, 5);
  LatticeParams p = variant(2);
  p.mu = 0.0;
  const Rules rules(p);
  Counters counters;
  const NodeIndex c = setup(g, 0b010000, 0, false, 0b010000, 0);  // SW into bulk -> NW
  RandomStream rng(1, 0, 0, 0, Purpose::node_update);
  effects::resolve_obstacles<true>(g, c, rng, rules, counters);
  EXPECT_EQ(g[c].movers, 0b000100);
}

}  // namespace
}  // namespace silofill::lattice
