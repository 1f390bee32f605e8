// Injection (physics.md §1.4.1): with probability Q per step one particle enters next to the pouring wall
// (column L-1), drop_height rows above that column's pile top, as a SW mover or as a rest particle. A full
// entry slot is counted (Counters::injection_blocked), never silently dropped.
#include "silofill/lattice/random.hpp"
#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {

void Silo::inject() {
  RandomStream rng(rules_.params.seed, member_, step_, 0xffffffffu, Purpose::injection);
  if (!rng.bernoulli(threshold(rules_.params.Q))) return;
  const int column = grid_.columns() - 1;
  const NodeIndex entry =
      grid_.index(column, top_[static_cast<std::size_t>(column)] + rules_.params.drop_height);
  const Node& node = grid_[entry];
  constexpr std::uint8_t kSW = 1u << 4;
  if (rules_.params.injection == InjectionState::sw_mover) {
    if ((node.movers & kSW) || node.particles() >= kNodeCapacity || node.obstacle()) {
      ++counters_.injection_blocked;
      return;
    }
    add_particles(entry, kSW, 0);
  } else {
    if (node.rest >= rules_.params.rest_capacity || node.particles() >= kNodeCapacity || node.is(kBulk)) {
      ++counters_.injection_blocked;
      return;
    }
    add_particles(entry, 0, 1);
  }
}

}  // namespace silofill::lattice
