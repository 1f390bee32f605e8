// The step, compiled once per combination of switchable effects (gravity, collisions, friction): a scene
// that switches an effect off runs an instantiation in which that effect's code does not exist.
#include "silofill/lattice/effects/collisions.hpp"
#include "silofill/lattice/effects/gravity.hpp"
#include "silofill/lattice/effects/obstacles.hpp"
#include "silofill/lattice/random.hpp"
#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {

namespace {
constexpr std::uint32_t kObstaclePurposeBit = 0x80000000u;  // a second stream per node and step
}

template <bool Gravity, bool Collisions, bool Friction>
void step_with(Silo& s) {
  s.inject();
  s.update_support();
  s.update_connectivity();

  const LatticeParams& p = s.rules_.params;
  for (NodeIndex n : s.active_) {
    Node& node = s.grid_[n];
    if (node.movers == 0 && (node.rest == 0 || node.is(kBulk))) continue;
    RandomStream rng(p.seed, s.member_, s.step_, n, Purpose::node_update);
    if constexpr (Gravity) effects::apply_gravity(node, rng, s.rules_);
    if constexpr (Collisions) effects::apply_collisions(node, rng, s.rules_, s.counters_);
    effects::apply_rest_rule(node, rng, s.rules_);
  }
  auto resolve = [&](NodeIndex n) {
    RandomStream rng(p.seed, s.member_, s.step_, n ^ kObstaclePurposeBit, Purpose::node_update);
    effects::resolve_obstacles<Friction>(s.grid_, n, rng, s.rules_, s.counters_);
  };
  for (NodeIndex n : s.active_) resolve(n);

  // A free (non-connected) rest node can receive up to six movers: where that would put more than six
  // particles on it, it becomes an obstacle for this step and the movers aimed at it are resolved again.
  for (bool again = true; again;) {
    again = false;
    s.touched_.clear();
    for (NodeIndex n : s.active_) {
      std::uint8_t movers = s.grid_[n].movers;
      for (int k = 0; k < kDirections; ++k) {
        if (!(movers & (1u << k))) continue;
        const NodeIndex t = s.grid_.neighbour(n, k);
        if (!s.grid_.inside(t) || s.grid_[t].rest == 0) continue;
        if (s.arrivals_[t]++ == 0) s.touched_.push_back(t);
      }
    }
    for (NodeIndex t : s.touched_) {
      Node& target = s.grid_[t];
      if (target.rest + s.arrivals_[t] > kNodeCapacity && !target.obstacle()) {
        target.flags = static_cast<std::uint8_t>(target.flags | kFull);
        ++s.counters_.full_marks;
        again = true;
      }
    }
    for (NodeIndex t : s.touched_) s.arrivals_[t] = 0;
    if (again)
      for (NodeIndex t : s.touched_)
        if (s.grid_[t].is(kFull))
          for (int k = 0; k < kDirections; ++k) {
            const NodeIndex source = s.grid_.neighbour(t, k);
            if (s.grid_.inside(source) && s.grid_[source].is(kActive)) resolve(source);
          }
  }
  s.stream();
}

namespace detail {
using StepFn = void (*)(Silo&);

StepFn select_step(bool gravity, bool collisions, bool friction) {
  static constexpr StepFn table[8] = {
      &step_with<false, false, false>, &step_with<false, false, true>, &step_with<false, true, false>,
      &step_with<false, true, true>,   &step_with<true, false, false>, &step_with<true, false, true>,
      &step_with<true, true, false>,   &step_with<true, true, true>,
  };
  return table[(gravity ? 4 : 0) + (collisions ? 2 : 0) + (friction ? 1 : 0)];
}
}  // namespace detail

}  // namespace silofill::lattice
