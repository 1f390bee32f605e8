// The step, compiled once per combination of switchable effects (gravity, collisions, friction, erosion) and
// number of species: a scene that switches an effect off runs an instantiation in which that effect's code
// does not exist, and a one-species scene one in which no species bit is ever read or written.
#include <array>
#include <bit>
#include <utility>

#include "silofill/lattice/effects/collisions.hpp"
#include "silofill/lattice/effects/gravity.hpp"
#include "silofill/lattice/effects/obstacles.hpp"
#include "silofill/lattice/random.hpp"
#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {

namespace {
constexpr std::uint32_t kObstaclePurposeBit = 0x80000000u;  // a second stream per node and step
}

template <bool Gravity, bool Collisions, bool Friction, bool Mixture, bool Erosion>
void step_with(Silo& s) {
  s.inject();
  if constexpr (Erosion) s.expire_loose();
  s.update_support();
  s.update_connectivity();

  const LatticeParams& p = s.rules_.params;
  // Two species: an active bulk node (one that became bulk while holding movers) gains rest particles when
  // its movers stop there; what it gains during the step is what it holds after the rules minus before.
  auto record_active_bulk = [&](int sign) {
    for (NodeIndex n : s.active_)
      if (const Node& node = s.grid_[n]; node.is(kBulk))
        s.deposits_.add(s.grid_.column(n), sign * node.rest, sign * node.rest_up);
  };
  if constexpr (Mixture) record_active_bulk(-1);
  for (NodeIndex n : s.active_) {
    Node& node = s.grid_[n];
    if (node.movers == 0 && (node.rest == 0 || node.is(kBulk))) continue;
    RandomStream rng(p.seed, s.member_, s.step_, n, Purpose::node_update);
    std::uint8_t open_below = 0x30;
    if (p.rest_fall == RestFall::free && node.rest > 0 && !node.is(kBulk))
      for (int k : {4, 5})
        if (const NodeIndex t = s.grid_.neighbour(n, k); s.grid_.inside(t) && s.grid_[t].obstacle())
          open_below = static_cast<std::uint8_t>(open_below & ~(1u << k));
    if constexpr (Erosion) {
      if (s.rules_.runners && node.is(kLoose) && node.rest > 0) open_below = s.open_channels(n);
      if (node.runners) effects::mature_runners(node, rng, s.rules_);
    }
    if constexpr (Mixture) {
      // Constructing a stream computes nothing; a block is drawn only when a species decision needs one.
      RandomStream species(p.seed, s.member_, s.step_, n, Purpose::species);
      if constexpr (Gravity) effects::apply_gravity<true>(node, rng, &species, s.rules_, open_below);
      if constexpr (Collisions) effects::apply_collisions<true>(node, rng, &species, s.rules_, s.counters_);
      effects::apply_rest_rule<true>(node, &species, s.rules_);
    } else {
      if constexpr (Gravity) effects::apply_gravity<false>(node, rng, nullptr, s.rules_, open_below);
      if constexpr (Collisions) effects::apply_collisions<false>(node, rng, nullptr, s.rules_, s.counters_);
    }
  }
  Deposits* deposits = Mixture ? &s.deposits_ : nullptr;
  auto resolve = [&](NodeIndex n) {
    RandomStream rng(p.seed, s.member_, s.step_, n ^ kObstaclePurposeBit, Purpose::node_update);
    effects::resolve_obstacles<Friction, Mixture, Erosion>(s.grid_, n, rng, s.rules_, s.counters_, deposits,
                                                           &s.loosened_);
  };
  for (NodeIndex n : s.active_) resolve(n);

  // A free (non-connected) rest node can receive up to six movers: where that would put more than six
  // particles on it, it becomes an obstacle for this step and the movers aimed at it are resolved again. A
  // held loosened node (LooseNode::obstacle) is an obstacle, but the mover that loosened it may pass into it
  // (ErosionMover::pass): it is checked too.
  for (bool again = true; again;) {
    again = false;
    s.touched_.clear();
    // The count of each target's arrivals in its Node::incoming, which is zero outside streaming.
    for (NodeIndex n : s.active_) {
      const auto& offsets = s.grid_.offsets(n);
      // Over the set channels in ascending order (a branch per mover, not six on random bits).
      for (unsigned movers = s.grid_[n].movers; movers != 0; movers &= movers - 1) {
        const int k = std::countr_zero(movers);
        const NodeIndex t = Grid::along(n, offsets, k);
        if (!s.grid_.inside(t) || s.grid_[t].rest == 0) continue;
        Node& target = s.grid_[t];
        if (target.incoming++ == 0) s.touched_.push_back(t);
      }
    }
    for (NodeIndex t : s.touched_) {
      Node& target = s.grid_[t];
      if (target.rest + target.incoming > kNodeCapacity && !target.is(kFull) &&
          (!target.obstacle() || target.is(kHeld))) {
        target.flags = static_cast<std::uint8_t>(target.flags | kFull);
        ++s.counters_.full_marks;
        again = true;
      }
    }
    for (NodeIndex t : s.touched_) s.grid_[t].incoming = 0;
    if (again)
      for (NodeIndex t : s.touched_)
        if (s.grid_[t].is(kFull))
          for (int k = 0; k < kDirections; ++k) {
            const NodeIndex source = s.grid_.neighbour(t, k);
            if (s.grid_.inside(source) && s.grid_[source].is(kActive)) resolve(source);
          }
  }
  if constexpr (Mixture) record_active_bulk(+1);
  if constexpr (Erosion) s.finish_erosion();
  s.stream_with<Mixture>();
}

namespace detail {
using StepFn = void (*)(Silo&);

template <int... I>
constexpr auto step_table(std::integer_sequence<int, I...>) {
  // Bit 4 erosion, 3 two species, 2 gravity, 1 collisions, 0 friction.
  return std::array<StepFn, sizeof...(I)>{
      &step_with<(I & 4) != 0, (I & 2) != 0, (I & 1) != 0, (I & 8) != 0, (I & 16) != 0>...};
}

StepFn select_step(bool gravity, bool collisions, bool friction, bool mixture, bool erosion) {
  static constexpr auto table = step_table(std::make_integer_sequence<int, 32>{});
  return table[(erosion ? 16 : 0) + (mixture ? 8 : 0) + (gravity ? 4 : 0) + (collisions ? 2 : 0) +
               (friction ? 1 : 0)];
}
}  // namespace detail

}  // namespace silofill::lattice
