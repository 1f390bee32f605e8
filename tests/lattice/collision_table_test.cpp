// The collision table over all 64 channel masks, for both collision sets.
#include "silofill/lattice/collision_table.hpp"

#include <gtest/gtest.h>

#include <bit>

#include "silofill/lattice/effects/collisions.hpp"

namespace silofill::lattice {
namespace {

int count(int mask) { return std::popcount(static_cast<unsigned>(mask)); }

TEST(CollisionTable, EveryOutcomeConservesMassAndMomentum) {
  for (CollisionSet set : {CollisionSet::fhp1, CollisionSet::all}) {
    const CollisionTable table(set);
    for (int m = 0; m < 64; ++m) {
      const auto mask = static_cast<std::uint8_t>(m);
      const CollisionOutcomes& o = table[mask];
      for (int i = 0; i < o.elastic_count; ++i) {
        EXPECT_EQ(count(o.elastic[i]), count(mask)) << m;
        EXPECT_EQ(momentum_of(o.elastic[i]), momentum_of(mask)) << m;
        EXPECT_NE(o.elastic[i], mask);
        EXPECT_LT(o.elastic[i], 64);
      }
      EXPECT_EQ(o.elastic_count > 0, o.dissipative_count > 0) << m;
      for (int i = 0; i < o.dissipative_count; ++i) {
        EXPECT_EQ(o.keep[i] & ~mask, 0) << "keeps a mover that was not there: " << m;
        EXPECT_EQ(momentum_of(o.keep[i]), momentum_of(mask)) << m;  // the stopped movers carried no momentum
      }
    }
  }
}

TEST(CollisionTable, Fhp1CollidesExactlyHeadOnPairsAndSymmetricTriples) {
  const CollisionTable table(CollisionSet::fhp1);
  int colliding = 0;
  for (int m = 0; m < 64; ++m) colliding += table.collides(static_cast<std::uint8_t>(m));
  EXPECT_EQ(colliding, 5);
  // E + W -> rotated +-60 deg: NE + SW or NW + SE; both stop in a dissipative collision.
  const CollisionOutcomes& pair = table[0b001001];
  ASSERT_EQ(pair.elastic_count, 2);
  EXPECT_EQ(pair.elastic[0] | pair.elastic[1], 0b110110);
  ASSERT_EQ(pair.dissipative_count, 1);
  EXPECT_EQ(pair.keep[0], 0);
  const CollisionOutcomes& triple = table[0b010101];
  ASSERT_EQ(triple.elastic_count, 1);
  EXPECT_EQ(triple.elastic[0], 0b101010);
}

TEST(CollisionTable, AllContainsFhp1WithTheSameOutcomes) {
  const CollisionTable fhp1(CollisionSet::fhp1), all(CollisionSet::all);
  int extra = 0;
  for (int m = 0; m < 64; ++m) {
    const auto mask = static_cast<std::uint8_t>(m);
    if (fhp1.collides(mask)) {
      ASSERT_TRUE(all.collides(mask));
      EXPECT_EQ(all[mask].elastic_count, fhp1[mask].elastic_count);
    } else {
      extra += all.collides(mask);
    }
  }
  EXPECT_GT(extra, 0);  // e.g. E + W + NE scatters to NE + NW + SE
  EXPECT_TRUE(all.collides(0b001011));
}

TEST(CollisionTable, RotateMask) {
  EXPECT_EQ(rotate_mask(0b000001, 1), 0b000010);
  EXPECT_EQ(rotate_mask(0b100000, 1), 0b000001);
  EXPECT_EQ(rotate_mask(0b001001, 3), 0b001001);
  for (int m = 0; m < 64; ++m) EXPECT_EQ(rotate_mask(rotate_mask(static_cast<std::uint8_t>(m), 2), 4), m);
}

// Species through every elastic outcome of both tables, for every assignment of species to the movers: the
// up movers land on channels of the outcome, as many as there were; an outcome that is a rotation of the
// configuration turns the up movers with it (by +-60 degrees when that rotation maps it).
TEST(CollisionTable, EveryOutcomeCarriesEverySpeciesAssignment) {
  std::int64_t checked = 0;
  for (CollisionSet set : {CollisionSet::fhp1, CollisionSet::all}) {
    const CollisionTable table(set);
    for (int m = 0; m < 64; ++m) {
      const auto mask = static_cast<std::uint8_t>(m);
      const CollisionOutcomes& o = table[mask];
      for (int i = 0; i < o.elastic_count; ++i)
        for (int up = m;; up = (up - 1) & m) {
          RandomStream species(5, static_cast<std::uint32_t>(m), static_cast<std::uint32_t>(i),
                               static_cast<std::uint32_t>(up), Purpose::species);
          const std::uint8_t to = o.elastic[i];
          const std::uint8_t carried =
              effects::carry_species(mask, static_cast<std::uint8_t>(up), to, species);
          EXPECT_EQ(carried & ~to, 0) << m << " -> " << int(to);
          EXPECT_EQ(count(carried), count(up)) << m << " -> " << int(to);
          const bool plus = rotate_mask(mask, 1) == to, minus = rotate_mask(mask, 5) == to;
          const auto turned_plus = rotate_mask(static_cast<std::uint8_t>(up), 1);
          const auto turned_minus = rotate_mask(static_cast<std::uint8_t>(up), 5);
          if (plus || minus) {
            EXPECT_TRUE((plus && carried == turned_plus) || (minus && carried == turned_minus))
                << m << " -> " << int(to) << " up " << up;
          }
          ++checked;
          if (up == 0) break;
        }
    }
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace silofill::lattice
