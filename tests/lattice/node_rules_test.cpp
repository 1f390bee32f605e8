// The per-node rules (gravity, collisions, the mover-rest rule, obstacles) over every node state: each mover
// mask, each rest count the capacity allows, connected or not, each pattern of obstacle neighbours, several
// random streams and every variant that changes a table — for one species (the instantiation without species
// bits) and for two species over every assignment of species to the node's movers and rest particles.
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

// The centre node (2, 2) of a small grid in the given state, with bulk neighbours (one rest particle each,
// of species up where `obstacles_up` has the bit) in the directions of `obstacles`.
NodeIndex setup(Grid& g, int movers, int movers_up, int rest, int rest_up, bool connected, int obstacles,
                int obstacles_up = 0) {
  const NodeIndex c = g.index(2, 2);
  for (int k = 0; k < 6; ++k) {
    Node& nb = g[g.neighbour(c, k)];
    nb = Node{};
    if (obstacles & (1 << k)) {
      nb.rest = 1;
      nb.rest_up = (obstacles_up >> k) & 1;
      nb.flags = kBulk | kConnected;
    }
  }
  Node& n = g[c];
  n = Node{};
  n.movers = static_cast<std::uint8_t>(movers);
  n.movers_up = static_cast<std::uint8_t>(movers_up);
  n.rest = static_cast<std::uint8_t>(rest);
  n.rest_up = static_cast<std::uint8_t>(rest_up);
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

LatticeParams two_species_variant(int v) {
  LatticeParams p = variant(v);
  p.two_species = true;
  p.Q_up = p.Q_dn = 0.5 * p.Q;
  p.mu_up = 0.7;
  p.mu_dn = 0.2;
  p.mu_up_dn = 0.4;
  p.mu_dn_up = 0.9;
  return p;
}

// Every rule of one node and step, in the engine's order, for one or two species.
template <bool Mixture>
void apply_all(Grid& g, NodeIndex c, const Rules& rules, Counters& counters, Deposits& deposits,
               std::uint32_t stream, std::uint32_t a, std::uint32_t b) {
  RandomStream rng(42, stream, a, b, Purpose::node_update);
  RandomStream species(42, stream, a, b, Purpose::species);
  RandomStream* s = Mixture ? &species : nullptr;
  effects::apply_gravity<Mixture>(g[c], rng, s, rules);
  effects::apply_collisions<Mixture>(g[c], rng, s, rules, counters);
  effects::apply_rest_rule<Mixture>(g[c], s, rules);
  RandomStream obstacle_rng(42, stream, a, b ^ 0x80000000u, Purpose::node_update);
  effects::resolve_obstacles<true, Mixture>(g, c, obstacle_rng, rules, counters,
                                            Mixture ? &deposits : nullptr);
}

// What must hold after the rules, whatever the state: counts in all and per species, capacity, species bits
// only on particles, no mover aimed at an obstacle. Returns a failure description, empty if none.
std::string check_after(const Grid& g, NodeIndex c, const Totals& before, const Deposits& deposits,
                        std::int64_t deposited_before) {
  const Totals after = totals(g, c);
  if (after.particles != before.particles) return "particles not conserved";
  if (after.up != before.up) return "species not conserved";
  if (g[c].particles() > kNodeCapacity) return "node above capacity";
  if ((g[c].movers_up & ~g[c].movers) != 0) return "species bit on an empty channel";
  if (g[c].rest_up > g[c].rest) return "more up rest particles than rest particles";
  for (int k = 0; k < 6; ++k) {
    if ((g[c].movers & (1 << k)) && g[g.neighbour(c, k)].obstacle()) return "mover aimed at an obstacle";
    if (g[g.neighbour(c, k)].particles() > kNodeCapacity) return "neighbour above capacity";
  }
  // Every particle that stopped on a bulk neighbour is recorded as deposited (two species).
  std::int64_t on_obstacles = 0;
  for (int k = 0; k < 6; ++k)
    on_obstacles += g[g.neighbour(c, k)].is(kBulk) ? g[g.neighbour(c, k)].rest - 1 : 0;
  std::int64_t deposited = 0;
  for (std::int64_t d : deposits.total) deposited += d;
  if (!deposits.total.empty() && deposited - deposited_before != on_obstacles) return "deposit not recorded";
  return "";
}

TEST(NodeRules, OneSpeciesConservesParticlesAndCapacityOverEveryState) {
  Grid g(5, 5);
  Deposits none;
  std::int64_t states = 0;
  for (int v = 0; v < 32; ++v) {
    const Rules rules(variant(v));
    Counters counters;
    for (int movers = 0; movers < 64; ++movers)
      for (int rest = 0; rest + std::popcount(static_cast<unsigned>(movers)) <= kNodeCapacity; ++rest)
        for (int connected = 0; connected < 2; ++connected)
          for (int obstacles = 0; obstacles < 64; ++obstacles)
            for (std::uint32_t stream = 0; stream < 2; ++stream) {
              const NodeIndex c = setup(g, movers, 0, rest, 0, connected, obstacles);
              const Totals before = totals(g, c);
              apply_all<false>(g, c, rules, counters, none, stream, static_cast<std::uint32_t>(movers),
                               static_cast<std::uint32_t>(obstacles * 64 + rest));
              const std::string failure = check_after(g, c, before, none, 0);
              ASSERT_EQ(failure, "") << "v=" << v << " movers=" << movers << " rest=" << rest
                                     << " obstacles=" << obstacles;
              // The one-species rules never write a species bit.
              ASSERT_EQ(totals(g, c).up, 0);
              ++states;
            }
  }
  EXPECT_GT(states, 1'000'000);
}

// Two species: every node state — mover mask, which movers are up, rest count, how many rest particles are
// up, connected or not — under every variant, against obstacle patterns that include none, all, exactly
// the movers' targets and their complement; and every state against all 64 patterns under a variant and an
// obstacle species pattern that cycle with the state.
TEST(NodeRules, TwoSpeciesConserveEachSpeciesOverEveryStateAndSpeciesAssignment) {
  Grid g(5, 5);
  std::int64_t states = 0;
  std::vector<Rules> rules;
  for (int v = 0; v < 32; ++v) rules.emplace_back(two_species_variant(v));
  Counters counters;
  Deposits deposits;
  deposits.resize(g.columns());
  auto one = [&](int v, int movers, int up, int rest, int rest_up, int connected, int obstacles,
                 int obstacles_up) {
    const NodeIndex c = setup(g, movers, up, rest, rest_up, connected, obstacles, obstacles_up);
    const Totals before = totals(g, c);
    std::int64_t deposited_before = 0;
    for (std::int64_t d : deposits.total) deposited_before += d;
    apply_all<true>(g, c, rules[static_cast<std::size_t>(v)], counters, deposits,
                    static_cast<std::uint32_t>(rest_up), static_cast<std::uint32_t>(movers * 64 + up),
                    static_cast<std::uint32_t>((obstacles * 64 + obstacles_up) * 8 + rest));
    const std::string failure = check_after(g, c, before, deposits, deposited_before);
    ++states;
    return failure.empty()
               ? failure
               : failure + " (v=" + std::to_string(v) + " movers=" + std::to_string(movers) +
                     " up=" + std::to_string(up) + " rest=" + std::to_string(rest) +
                     " rest_up=" + std::to_string(rest_up) + " obstacles=" + std::to_string(obstacles) + ")";
  };
  int cycle = 0;
  for (int movers = 0; movers < 64; ++movers)
    for (int up = movers;; up = (up - 1) & movers) {  // every subset of the movers
      for (int rest = 0; rest + std::popcount(static_cast<unsigned>(movers)) <= kNodeCapacity; ++rest)
        for (int rest_up = 0; rest_up <= rest; ++rest_up)
          for (int connected = 0; connected < 2; ++connected) {
            for (int v = 0; v < 32; ++v)
              for (int obstacles : {0, 63, movers, 63 & ~movers}) {
                const std::string f =
                    one(v, movers, up, rest, rest_up, connected, obstacles, (up * 5 + v) & 63);
                ASSERT_EQ(f, "");
              }
            for (int obstacles = 0; obstacles < 64; ++obstacles, ++cycle) {
              const std::string f =
                  one(cycle % 32, movers, up, rest, rest_up, connected, obstacles, cycle & 63);
              ASSERT_EQ(f, "");
            }
          }
      if (up == 0) break;
    }
  EXPECT_EQ(states, 4860 * 2 * (32 * 4 + 64));  // 4860 node states with species, connected or not
  EXPECT_GT(counters.friction_stops, 0);
  EXPECT_GT(counters.elastic + counters.dissipative, 0);
}

// Without gravity and obstacles, collisions and the mover-rest rule conserve the movers' momentum exactly
// (dissipation stops only zero-momentum groups), for one species and for two.
TEST(NodeRules, CollisionsConserveMomentumOverEveryState) {
  Grid g(5, 5);
  Deposits deposits;
  deposits.resize(g.columns());
  for (int v = 0; v < 32; ++v) {
    LatticeParams p = two_species_variant(v);
    p.g = 0.0;
    const Rules one(variant(v)), two(p);
    Counters counters;
    for (int movers = 0; movers < 64; ++movers)
      for (int rest = 0; rest + std::popcount(static_cast<unsigned>(movers)) <= kNodeCapacity; ++rest)
        for (std::uint32_t stream = 0; stream < 8; ++stream) {
          for (bool mixture : {false, true}) {
            const int up = mixture ? movers & static_cast<int>(stream * 11) : 0;
            const NodeIndex c = setup(g, movers, up, rest, mixture ? rest / 2 : 0, false, 0);
            const Momentum before = momentum_of(g[c].movers);
            RandomStream rng(7, stream, static_cast<std::uint32_t>(movers), static_cast<std::uint32_t>(rest),
                             Purpose::node_update);
            RandomStream species(7, stream, static_cast<std::uint32_t>(movers),
                                 static_cast<std::uint32_t>(rest), Purpose::species);
            if (mixture) {
              effects::apply_collisions<true>(g[c], rng, &species, two, counters);
              effects::apply_rest_rule<true>(g[c], &species, two);
              effects::resolve_obstacles<true, true>(g, c, rng, two, counters, &deposits);
            } else {
              effects::apply_collisions<false>(g[c], rng, nullptr, one, counters);
              effects::resolve_obstacles<true, false>(g, c, rng, one, counters, nullptr);
            }
            ASSERT_EQ(momentum_of(g[c].movers), before)
                << "v=" << v << " movers=" << movers << " rest=" << rest << " mixture=" << mixture;
          }
        }
    EXPECT_GT(counters.elastic, 0);
    EXPECT_GT(counters.dissipative, 0);
  }
}

// A head-on pair turns by +-60 degrees as the outcome says, each particle with its species: E (up) + W (dn)
// becomes NE (up) + SW (dn) or SE (up) + NW (dn) — never a 120-degree turn of each particle.
TEST(NodeRules, ElasticPairsTurnEachParticleBySixtyDegrees) {
  RandomStream species(1, 0, 0, 0, Purpose::species);
  constexpr std::uint8_t E = 1, NE = 2, NW = 4, W = 8, SW = 16, SE = 32;
  EXPECT_EQ(effects::carry_species(E | W, E, NE | SW, species), NE);
  EXPECT_EQ(effects::carry_species(E | W, E, NW | SE, species), SE);
  EXPECT_EQ(effects::carry_species(E | W, W, NW | SE, species), NW);
  EXPECT_EQ(effects::carry_species(NE | SW, NE, NW | SE, species), NW);
  // A symmetric triple turns by +60 or -60 degrees: both senses occur, each particle keeps its species.
  int plus = 0, minus = 0;
  for (std::uint32_t s = 0; s < 200; ++s) {
    RandomStream r(1, s, 0, 0, Purpose::species);
    const std::uint8_t up = effects::carry_species(E | NW | SW, E, NE | W | SE, r);
    plus += up == NE;
    minus += up == SE;
  }
  EXPECT_EQ(plus + minus, 200);
  // Each sense with probability 1/2: 200 draws give 100 +- 7; both below 60 has probability < 1e-8.
  EXPECT_GT(plus, 60);
  EXPECT_GT(minus, 60);
}

// The friction matrix: with mu_up_up = 0, mu_up_dn = 1, mu_dn_up = 1, mu_dn_dn = 0 a mover stops exactly when
// the obstacle's particle is of the other species; on a mixed obstacle the threshold is the average.
TEST(NodeRules, FrictionUsesTheMoverAndObstacleSpecies) {
  LatticeParams p = variant(0);
  p.two_species = true;
  p.Q_up = p.Q_dn = 0.5 * p.Q;
  p.mu_up = 0.0;
  p.mu_dn = 0.0;
  p.mu_up_dn = 1.0;
  p.mu_dn_up = 1.0;
  const Rules rules(p);
  Grid g(5, 5);
  Deposits deposits;
  deposits.resize(g.columns());
  for (int mover_up = 0; mover_up < 2; ++mover_up)
    for (int obstacle_up = 0; obstacle_up < 2; ++obstacle_up)
      for (std::uint32_t s = 0; s < 50; ++s) {
        Counters counters;
        // A SW mover whose SW neighbour is bulk.
        const NodeIndex c =
            setup(g, 0b010000, mover_up ? 0b010000 : 0, 0, 0, false, 0b010000, obstacle_up ? 0b010000 : 0);
        RandomStream rng(3, s, 0, 0, Purpose::node_update);
        effects::resolve_obstacles<true, true>(g, c, rng, rules, counters, &deposits);
        EXPECT_EQ(counters.friction_stops, mover_up != obstacle_up ? 1 : 0)
            << "mover_up=" << mover_up << " obstacle_up=" << obstacle_up;
        EXPECT_EQ(g[c].rest_up, mover_up && counters.friction_stops ? 1 : 0);
      }
  // Averaged thresholds, and exactly the one-species threshold when all frictions are equal.
  EXPECT_EQ(rules.friction(kUp, 4, 1), (3 * kOne32) / 4);
  EXPECT_EQ(rules.friction(kDn, 3, 1), kOne32 / 3);
  LatticeParams equal = p;
  equal.mu = 0.3;
  equal.mu_up = equal.mu_dn = equal.mu_up_dn = equal.mu_dn_up = 0.3;
  const Rules same(equal);
  for (int a : {kDn, kUp})
    for (int rest = 1; rest <= kNodeCapacity; ++rest)
      for (int up = 0; up <= rest; ++up) EXPECT_EQ(same.friction(a, rest, up), same.mu);
}

TEST(NodeRules, FrictionOffNeverStopsAtAnObstacleWithRoomToReflect) {
  Grid g(5, 5);
  LatticeParams p = variant(0);
  p.mu = 1.0;  // would always stop, but the friction effect is compiled out
  const Rules rules(p);
  Counters counters;
  const NodeIndex c = setup(g, 0b010000, 0, 0, 0, false, 0b010000);  // a SW mover, SW neighbour bulk
  RandomStream rng(1, 0, 0, 0, Purpose::node_update);
  effects::resolve_obstacles<false, false>(g, c, rng, rules, counters, nullptr);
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
  const NodeIndex c = setup(g, 0b010000, 0, 0, 0, false, 0b010000);  // SW into bulk -> NW
  RandomStream rng(1, 0, 0, 0, Purpose::node_update);
  effects::resolve_obstacles<true, false>(g, c, rng, rules, counters, nullptr);
  EXPECT_EQ(g[c].movers, 0b000100);
}

}  // namespace
}  // namespace silofill::lattice
