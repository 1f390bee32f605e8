// A silo with two species: each species conserved for every effect combination and variant, the feed split,
// the one-species dynamics reproduced exactly when the species have equal frictions, species labels that do
// not segregate by themselves, and the species observables (profiles, Phi, the majority snapshot).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "bulk_record.hpp"
#include "silofill/lattice/ensemble.hpp"
#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {
namespace {

LatticeParams small_mixture() {
  LatticeParams p;
  p.columns = 24;
  p.Q = 0.4;
  p.two_species = true;
  p.Q_up = 0.25;
  p.Q_dn = 0.15;
  p.mu_up = 0.25;
  p.mu_dn = 0.08;
  p.particles = 1500;
  p.members = 3;
  return p;
}

void run(Silo& s, std::int64_t particles) {
  while (s.counters().injected < particles) s.step();
}

TEST(SiloSpecies, ConservesEachSpeciesForEveryEffectCombination) {
  for (int effects = 0; effects < 8; ++effects) {
    LatticeParams p = small_mixture();
    p.gravity_on = effects & 4;
    p.collisions_on = effects & 2;
    p.friction_on = effects & 1;
    Silo s(p, 0);
    for (int step = 0; step < 4000; ++step) s.step();
    EXPECT_NO_THROW(s.check_conservation()) << "effects=" << effects;
    EXPECT_EQ(s.particles_present_up() + s.counters().lost_up, s.counters().injected_up);
    EXPECT_GT(s.counters().injected_up, 0);
    EXPECT_LT(s.counters().injected_up, s.counters().injected);
  }
}

TEST(SiloSpecies, ConservesEachSpeciesForEveryVariant) {
  for (int v = 0; v < 128; ++v) {
    LatticeParams p = small_mixture();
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
    // What became bulk is recorded: every bulk particle of the silo, per species.
    testing::expect_deposits_are_the_bulk(s, "variant " + std::to_string(v));
  }
}

TEST(SiloSpecies, OneSpeciesSiloRejectsSpeciesBitsAndBadMixtures) {
  LatticeParams p = small_mixture();
  p.two_species = false;
  Silo mono(p, 0);
  EXPECT_THROW(mono.add_particles(mono.grid().index(3, 5), 1, 0, 1, 0), std::invalid_argument);
  LatticeParams bad = small_mixture();
  bad.Q_dn = 0.2;  // Q_up + Q_dn != Q
  EXPECT_THROW(Silo(bad, 0), std::invalid_argument);
  bad = small_mixture();
  bad.mu_up_dn = 1.5;
  EXPECT_THROW(Silo(bad, 0), std::invalid_argument);
}

// The feed: up with probability Q_up, dn with Q_dn per step. Over N steps the up count is binomial; the
// test allows 5 standard deviations.
TEST(SiloSpecies, FeedSplitsByTheSpeciesFluxes) {
  LatticeParams p = small_mixture();
  p.columns = 60;
  Silo s(p, 2);
  run(s, 20000);
  const double steps = s.steps();
  const double up = static_cast<double>(s.counters().injected_up + s.counters().injection_blocked_up);
  const double all = static_cast<double>(s.counters().injected + s.counters().injection_blocked);
  EXPECT_LT(std::abs(up - p.Q_up * steps), 5 * std::sqrt(steps * p.Q_up * (1 - p.Q_up)));
  EXPECT_LT(std::abs(all - up - p.Q_dn * steps), 5 * std::sqrt(steps * p.Q_dn * (1 - p.Q_dn)));
}

LatticeParams mono_small() {
  LatticeParams p;
  p.columns = 40;
  p.Q = 0.3;
  p.mu = 0.25;
  p.particles = 4000;
  return p;
}

LatticeParams as_equal_mixture(LatticeParams p) {
  p.two_species = true;
  p.Q_up = p.Q_dn = 0.5 * p.Q;
  p.mu_up = p.mu_dn = p.mu;
  return p;
}

// A one-species scene run as two species of equal friction: the species draws have a stream of their own and
// friction is the one-species threshold exactly (Rules::friction), so every member's history of particles —
// whatever their species — is the one-species history, and the profiles are identical to the last bit. This
// is the strongest form of "statistically identical": the difference is zero, not merely below 4 sigma.
TEST(SiloSpecies, EqualFrictionMixtureReproducesTheOneSpeciesRunExactly) {
  for (std::uint32_t member = 0; member < 3; ++member) {
    LatticeParams mono = mono_small();
    for (int variant = 0; variant < 2; ++variant) {
      mono.collision_set = variant ? CollisionSet::all : CollisionSet::fhp1;
      mono.rest_rule = variant ? RestRule::exchange : RestRule::pass;
      mono.stop_site = variant ? StopSite::on_obstacle : StopSite::in_place;
      const MemberProfiles one = run_member(mono, member);
      const MemberProfiles two = run_member(as_equal_mixture(mono), member);
      ASSERT_TRUE(one.steady);
      EXPECT_EQ(one.end_step, two.end_step);
      EXPECT_EQ(one.counters.moves, two.counters.moves);
      EXPECT_EQ(one.counters.friction_stops, two.counters.friction_stops);
      EXPECT_EQ(one.counters.elastic, two.counters.elastic);
      for (std::size_t b = 0; b < one.h.size(); ++b) {
        EXPECT_EQ(one.h[b], two.h[b]) << "column " << b;
        EXPECT_EQ(one.R[b], two.R[b]) << "column " << b;
        EXPECT_EQ(one.J[b], two.J[b]) << "column " << b;
      }
      EXPECT_GT(two.counters.injected_up, 0);
    }
  }
}

// With equal frictions and equal feeds the labels are exchangeable, so nothing may tell them apart: over the
// silo, the up fraction of the rolling particles and of what became bulk is 1/2, and the far-minus-near rise
// of Phi_dn is 0. Criterion: |estimate - expectation| < 4 standard errors over 16 independent members
// (a false alarm has probability ~1e-3 per quantity under a t distribution with 15 degrees of freedom).
TEST(SiloSpecies, EqualSpeciesDoNotSegregate) {
  LatticeParams p = as_equal_mixture(mono_small());
  p.members = 16;
  const EnsembleProfiles e = run_ensemble(p, 2);
  std::vector<double> rolling_up, deposited_up;
  for (const MemberProfiles& m : e.members) {
    rolling_up.push_back(std::accumulate(m.R_up.begin(), m.R_up.end(), 0.0) /
                         std::accumulate(m.R.begin(), m.R.end(), 0.0));
    deposited_up.push_back(deposited_up_fraction(m, 0, p.columns));
  }
  for (const Estimate& x : {estimate_of(rolling_up), estimate_of(deposited_up)}) {
    EXPECT_GT(x.err, 0.0);
    EXPECT_LT(std::abs(x.mean - 0.5), 4 * x.err) << x.mean << " +- " << x.err;
  }
  const Estimate rise = e.species.phi_dn_rise;
  EXPECT_LT(std::abs(rise.mean), 4 * rise.err) << rise.mean << " +- " << rise.err;
}

TEST(SiloSpecies, ThreadCountDoesNotChangeTheSpeciesProfiles) {
  LatticeParams p = small_mixture();
  p.members = 4;
  const EnsembleProfiles one = run_ensemble(p, 1), two = run_ensemble(p, 2);
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::isfinite(a[i]) || std::isfinite(b[i])) {
        EXPECT_EQ(a[i], b[i]) << "column " << i;
      }
  };
  same(one.species.R_up, two.species.R_up);
  same(one.species.J_dn, two.species.J_dn);
  same(one.species.phi_dn, two.species.phi_dn);
  EXPECT_EQ(one.species.phi_dn_rise.mean, two.species.phi_dn_rise.mean);
}

TEST(SiloSpecies, ProfilesAddUpAndTheSnapshotShowsBothSpecies) {
  LatticeParams p = small_mixture();
  p.columns = 40;
  p.particles = 4000;
  p.members = 2;
  const EnsembleProfiles e = run_ensemble(p, 1);
  ASSERT_TRUE(e.two_species);
  const SpeciesProfiles& s = e.species;
  for (std::size_t b = 0; b < e.x.size(); ++b) {
    EXPECT_NEAR(s.R_up[b] + s.R_dn[b], e.R[b], 1e-12 * (1 + e.R[b]));
    EXPECT_NEAR(s.J_up[b] + s.J_dn[b], e.J[b], 1e-12 * (1 + std::abs(e.J[b])));
    if (std::isfinite(s.phi_up[b])) {
      EXPECT_NEAR(s.phi_up[b] + s.phi_dn[b], 1.0, 1e-12);
      EXPECT_GE(s.phi_up[b], 0.0);
      EXPECT_LE(s.phi_up[b], 1.0);
    }
  }
  const std::vector<std::uint8_t>& cells = e.members.front().species_snapshot;
  ASSERT_FALSE(cells.empty());
  EXPECT_EQ(cells.size() % static_cast<std::size_t>(p.columns), 0u);
  EXPECT_GT(std::count(cells.begin(), cells.end(), kUpMajority), 100);
  EXPECT_GT(std::count(cells.begin(), cells.end(), kDnMajority), 100);
}

}  // namespace
}  // namespace silofill::lattice
