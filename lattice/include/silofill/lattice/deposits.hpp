// What becomes bulk, per column and species (two-species runs): the record behind Phi_a(x), the composition
// of the grains that join the static phase at x (physics.md §1.5). Cumulative from the start of the run; the
// recorder takes differences over its window. A grain joins the bulk when its node becomes bulk (support),
// when a mover stops on a bulk node it hits (StopSite::on_obstacle), or when a mover on a node that has just
// become bulk stops there (a dissipative collision or friction); bulk is permanent, so nothing is taken off.
#pragma once

#include <cstdint>
#include <vector>

namespace silofill::lattice {

struct Deposits {
  std::vector<std::int64_t> total, up;  // per column

  void resize(int columns) {
    total.assign(static_cast<std::size_t>(columns), 0);
    up.assign(static_cast<std::size_t>(columns), 0);
  }
  void add(int column, int particles, int up_particles) {
    total[static_cast<std::size_t>(column)] += particles;
    up[static_cast<std::size_t>(column)] += up_particles;
  }
};

}  // namespace silofill::lattice
