// Streaming (physics.md §1.4.6): every mover moves one bond, all in parallel (double-buffered through each
// target node's incoming mask, Node::incoming). A mover leaving the allocated rows through the open top is
// lost (counted). Afterwards the active list is rebuilt from the nodes that still hold movers or non-bulk
// rest particles. Two species: the species bits travel along (an incoming mask beside the grid); one species
// never touches them. Runners (ErosionRelease::run) travel along in Node::incoming_runners.
#include <bit>

#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {

void Silo::stream() {
  if (two_species())
    stream_with<true>();
  else
    stream_with<false>();
}

template <bool Mixture>
void Silo::stream_with() {
  // Local copies: the byte stores below may alias any member, which would be reloaded after each of them.
  std::uint8_t* const incoming_up = incoming_up_.data();
  std::int64_t moves = 0, lost = 0, lost_up = 0;
  // The targets, each once, in the order of their first arrival: written unconditionally and counted when
  // new (a branch on whether a target was new was mispredicted about every other mover).
  touched_.resize(kDirections * active_.size());
  NodeIndex* const touched = touched_.data();
  std::size_t touched_count = 0;
  for (NodeIndex n : active_) {
    Node& node = grid_[n];
    std::uint8_t movers = node.movers;
    const auto& offsets = grid_.offsets(n);
    while (movers) {
      const int k = std::countr_zero(static_cast<unsigned>(movers));
      movers = static_cast<std::uint8_t>(movers & (movers - 1));
      const NodeIndex t = Grid::along(n, offsets, k);
      ++moves;
      if (!grid_.inside(t)) {
        ++lost;
        if constexpr (Mixture)
          if (node.movers_up & (1u << k)) ++lost_up;
        continue;
      }
      Node& target = grid_[t];
      touched[touched_count] = t;
      touched_count += target.incoming == 0 ? 1 : 0;
      target.incoming = static_cast<std::uint8_t>(target.incoming | (1u << k));
      if (node.runners & (1u << k))
        target.incoming_runners = static_cast<std::uint8_t>(target.incoming_runners | (1u << k));
      if constexpr (Mixture)
        if (node.movers_up & (1u << k))
          incoming_up[t] = static_cast<std::uint8_t>(incoming_up[t] | (1u << k));
    }
    node.movers = 0;
    node.runners = 0;
    if constexpr (Mixture) node.movers_up = 0;
    // Connectivity is recomputed each step for the active nodes; a node that leaves the list must not keep
    // a stale kConnected (an empty node would stay an obstacle forever). Nothing in this loop reads flags.
    const std::uint8_t clear = node.is(kBulk) ? (kActive | kFull) : (kActive | kFull | kConnected);
    node.flags = static_cast<std::uint8_t>(node.flags & ~clear);
  }
  counters_.moves += moves;
  counters_.lost += lost;
  counters_.lost_up += lost_up;
  touched_.resize(touched_count);

  for (NodeIndex t : touched_) {
    Node& node = grid_[t];
    node.movers = node.incoming;
    node.incoming = 0;
    node.runners = node.incoming_runners;  // zero without runners (ErosionRelease::run)
    node.incoming_runners = 0;
    if constexpr (Mixture) {
      node.movers_up = incoming_up_[t];
      incoming_up_[t] = 0;
    }
  }
  // The next active list: the nodes, each once, that hold movers or non-bulk rest particles, old ones first.
  // Written unconditionally and counted when kept: whether a node stays is close to a coin toss.
  next_active_.resize(active_.size() + touched_.size());
  NodeIndex* const next = next_active_.data();
  std::size_t kept = 0;
  auto keep = [&](NodeIndex n) {
    Node& node = grid_[n];
    const bool holds = node.movers != 0 || (node.rest != 0 && !node.is(kBulk));
    const bool add = holds && !node.is(kActive);
    node.flags = static_cast<std::uint8_t>(node.flags | (add ? kActive : 0));
    next[kept] = n;
    kept += add ? 1 : 0;
  };
  for (NodeIndex n : active_) keep(n);
  for (NodeIndex t : touched_) keep(t);
  next_active_.resize(kept);
  active_.swap(next_active_);
}

template void Silo::stream_with<false>();
template void Silo::stream_with<true>();

}  // namespace silofill::lattice
