// Injection (physics.md §1.4.1): with probability Q per step one particle enters next to the pouring wall
// (column L-1), drop_height rows above that column's pile top (Feed::drop) or on the node just above it
// (Feed::surface), as a SW mover or as a rest particle. A full entry slot is counted
// (Counters::injection_blocked), never silently dropped.
//
// Two species: the same single draw u decides; u < threshold(Q) feeds a particle, and it is of species up
// when u < threshold(Q_up), so up enters with probability Q_up and dn with Q - Q_up = Q_dn per step, and the
// feed of the particles (whatever their species) is the one-species feed draw for draw.
#include "silofill/lattice/random.hpp"
#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {

void Silo::inject() {
  RandomStream rng(rules_.params.seed, member_, step_, 0xffffffffu, Purpose::injection);
  const std::uint32_t u = rng.next();
  if (!(u < rules_.feed)) return;
  const bool up = u < rules_.feed_up;  // feed_up is 0 for one species
  const int column = grid_.columns() - 1;
  const int above = rules_.params.feed == Feed::drop ? rules_.params.drop_height : 1;
  const NodeIndex entry = grid_.index(column, top_[static_cast<std::size_t>(column)] + above);
  const Node& node = grid_[entry];
  constexpr std::uint8_t kSW = 1u << 4;
  bool blocked;
  if (rules_.params.injection == InjectionState::sw_mover)
    blocked = (node.movers & kSW) || node.particles() >= kNodeCapacity || node.obstacle();
  else
    blocked = node.rest >= rules_.params.rest_capacity || node.particles() >= kNodeCapacity || node.is(kBulk);
  if (blocked) {
    ++counters_.injection_blocked;
    if (up) ++counters_.injection_blocked_up;
    return;
  }
  const auto up_bit = static_cast<std::uint8_t>(up ? 1 : 0);
  if (rules_.params.injection == InjectionState::sw_mover)
    add_particles(entry, kSW, 0, static_cast<std::uint8_t>(up ? kSW : 0), 0);
  else
    add_particles(entry, 0, 1, 0, up_bit);
}

}  // namespace silofill::lattice
