// What happened in a lattice ensemble, from its members' event counters (lattice/rules.hpp Counters): the
// totals over all members and per injected grain, for summary.json. Collisions per grain say how often
// the restitution epsilon acts at all: it enters only the mover-mover collisions (docs/sweeps.md, the
// validity map over epsilon). Counted over the whole run of each member, transient included.
#pragma once

#include <nlohmann/json.hpp>

#include "silofill/lattice/ensemble.hpp"

namespace silofill::app {

// {"counted_over": ..., "totals": {"injected", "elastic", "dissipative", "friction_stops", "reflections",
//  "forced_stops", "moves"}, "per_injected_grain": {"collisions", "elastic", "dissipative",
//  "friction_stops", "reflections", "forced_stops", "moves"}, "elastic_fraction"}.
nlohmann::ordered_json event_counts_json(const lattice::EnsembleProfiles& ensemble);

}  // namespace silofill::app
