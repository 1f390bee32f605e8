// One ensemble member: a silo being filled (physics.md §1.4). The engine keeps an active list — the nodes
// that hold movers or non-bulk rest particles — and touches nothing else: neither the static bulk deep in the
// pile nor the empty space above the highest particle. Bulk is permanent (movers never enter a bulk node), so
// the support sweep is incremental and exact: a new rest node is checked, and a node that becomes bulk checks
// the rest nodes it supports.
//
// One step, in the order of physics.md §1.4: injection, support, wall connectivity, then per active node
// gravity, collisions and the mover-rest rule, then obstacles (friction or reflection), then streaming.
// The effects a scene switches off select another compiled instantiation of the step (silo_step.cpp), and so
// does the number of species: a one-species run steps through code that has no species bookkeeping at all.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "silofill/lattice/deposits.hpp"
#include "silofill/lattice/grid.hpp"
#include "silofill/lattice/rules.hpp"

namespace silofill::lattice {

class Silo {
 public:
  Silo(const LatticeParams& params, std::uint32_t member);

  void step();

  const Grid& grid() const { return grid_; }
  const Rules& rules() const { return rules_; }
  const Counters& counters() const { return counters_; }
  const std::vector<NodeIndex>& active() const { return active_; }
  std::uint32_t steps() const { return step_; }
  // Highest bulk row per column (0: only the floor).
  const std::vector<int>& top() const { return top_; }
  double mean_top() const { return static_cast<double>(top_sum_) / static_cast<double>(top_.size()); }
  std::int64_t particles_present() const;     // counted over the whole grid (slow; for checks)
  std::int64_t particles_present_up() const;  // the same for the up species
  // Throws std::runtime_error naming the counts when injected != present + lost, in all and (two species)
  // for each species.
  void check_conservation() const;
  bool two_species() const { return rules_.params.two_species; }
  // Two species: what has become bulk so far, per column and species.
  const Deposits& deposits() const { return deposits_; }

  // Effects (each in its own file); public for the tests of one effect at a time.
  void inject();               // injection.cpp
  void update_support();       // support.cpp
  void update_connectivity();  // connectivity.cpp
  void expire_loose();         // erosion.cpp: ends the loosening LooseUntil says is over
  void finish_erosion();       // erosion.cpp: the step's loosened nodes leave the bulk for good
  void stream();               // streaming.cpp (the instantiation for the run's number of species)
  // Puts particles on a node (tests, and the injection): the node joins the active list. `movers_up` (a
  // subset of `movers`) and `rest_up` (at most `rest`) are the up ones, for a two-species silo only.
  void add_particles(NodeIndex n, std::uint8_t movers, std::uint8_t rest, std::uint8_t movers_up = 0,
                     std::uint8_t rest_up = 0);

 private:
  template <bool Gravity, bool Collisions, bool Friction, bool Mixture, bool Erosion>
  friend void step_with(Silo&);
  template <bool Mixture>
  void stream_with();

  void activate(NodeIndex n);  // joins the active list now
  void make_bulk(NodeIndex n);
  // Whether the vessel or the bulk below holds node n up (Support, WallSupport), whatever n's own state.
  bool held_up(NodeIndex n) const;
  // Node n has just left the bulk: its column's top, the active list, and (ErosionSpread::unsupported) the
  // bulk above that it alone held up.
  void left_bulk(NodeIndex n);
  // The channels E, W, SW, SE of node n whose neighbour is not an obstacle (where runners may start).
  std::uint8_t open_channels(NodeIndex n) const;
  void grow_if_needed();

  Rules rules_;
  std::uint32_t member_;
  Grid grid_;
  std::uint32_t step_ = 0;
  Counters counters_;
  std::vector<NodeIndex> active_;
  std::vector<NodeIndex> next_active_;
  std::vector<int> top_;
  std::int64_t top_sum_ = 0;
  int highest_top_ = 0;
  std::vector<std::uint8_t> incoming_up_;  // streaming scratch of two species, indexed like the grid
  std::vector<NodeIndex> touched_;
  std::vector<NodeIndex> work_;  // support / connectivity scratch
  struct LooseNode {
    NodeIndex node;
    std::uint32_t since;  // the step it was loosened
  };
  std::vector<NodeIndex> loosened_;  // this step's loosened nodes (erosion)
  std::deque<LooseNode> loose_;      // nodes still loose, oldest first (LooseUntil::sweep, steps)
  Deposits deposits_;
  void (*step_fn_)(Silo&) = nullptr;
};

}  // namespace silofill::lattice
