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
  touched_.clear();
  // Local copies: the byte stores below may alias any member, which would be reloaded after each of them.
  std::uint8_t* const incoming_up = incoming_up_.data();
  std::int64_t moves = 0, lost = 0, lost_up = 0;
  for (NodeIndex n : active_) {
    Node& node = grid_[n];
    std::uint8_t movers = node.movers;
    const auto& offsets = grid_.offsets(n);
    while (movers) {
      const int k = std::countr_zero(static_cast<unsigned>(movers));
      movers = static_cast<std::uint8_t>(movers & (movers - 1));
      const auto t = static_cast<NodeIndex>(static_cast<std::int64_t>(n) + offsets[static_cast<std::size_t>(k)]);
      ++moves;
      if (!grid_.inside(t)) {
        ++lost;
        if constexpr (Mixture)
          if (node.movers_up & (1u << k)) ++lost_up;
        continue;
      }
      Node& target = grid_[t];
      if (target.incoming == 0) touched_.push_back(t);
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

  next_active_.clear();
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
  auto keep = [&](NodeIndex n) {
    Node& node = grid_[n];
    if (node.is(kActive)) return;
    if (node.movers == 0 && (node.rest == 0 || node.is(kBulk))) return;
    node.flags = static_cast<std::uint8_t>(node.flags | kActive);
    next_active_.push_back(n);
  };
  for (NodeIndex n : active_) keep(n);
  for (NodeIndex t : touched_) keep(t);
  active_.swap(next_active_);
}

template void Silo::stream_with<false>();
template void Silo::stream_with<true>();

}  // namespace silofill::lattice
