#include "silofill/lattice/collision_table.hpp"

#include <bit>
#include <stdexcept>

namespace silofill::lattice {
namespace {

constexpr int kMx[6] = {2, 1, -1, -2, -1, 1};
constexpr int kMy[6] = {0, 1, 1, 0, -1, -1};

bool is_fhp1(std::uint8_t mask) {
  constexpr std::uint8_t kFhp1[] = {0b001001, 0b010010, 0b100100, 0b010101, 0b101010};
  for (std::uint8_t m : kFhp1)
    if (mask == m) return true;
  return false;
}

void push(std::array<std::uint8_t, 8>& list, std::uint8_t& count, std::uint8_t value) {
  if (count == list.size()) throw std::logic_error("collision table: too many outcomes");
  list[count++] = value;
}

}  // namespace

Momentum momentum_of(std::uint8_t mask) {
  Momentum p;
  for (int k = 0; k < 6; ++k)
    if (mask & (1u << k)) {
      p.mx += kMx[k];
      p.my += kMy[k];
    }
  return p;
}

CollisionTable::CollisionTable(CollisionSet set) {
  for (int mask = 0; mask < 64; ++mask) {
    const auto m = static_cast<std::uint8_t>(mask);
    if (set == CollisionSet::fhp1 && !is_fhp1(m)) continue;
    const Momentum p = momentum_of(m);
    CollisionOutcomes& o = outcomes_[m];
    for (int other = 0; other < 64; ++other)
      if (other != mask &&
          std::popcount(static_cast<unsigned>(other)) == std::popcount(static_cast<unsigned>(mask)) &&
          momentum_of(static_cast<std::uint8_t>(other)) == p)
        push(o.elastic, o.elastic_count, static_cast<std::uint8_t>(other));
    if (o.elastic_count == 0) continue;
    // Dissipation keeps the smallest sub-configurations that still carry the momentum.
    int smallest = 7;
    for (int sub = mask;; sub = (sub - 1) & mask) {
      if (momentum_of(static_cast<std::uint8_t>(sub)) == p)
        smallest = std::min(smallest, std::popcount(static_cast<unsigned>(sub)));
      if (sub == 0) break;
    }
    for (int sub = mask;; sub = (sub - 1) & mask) {
      if (std::popcount(static_cast<unsigned>(sub)) == smallest &&
          momentum_of(static_cast<std::uint8_t>(sub)) == p)
        push(o.keep, o.dissipative_count, static_cast<std::uint8_t>(sub));
      if (sub == 0) break;
    }
  }
}

}  // namespace silofill::lattice
