// What happened in a lattice ensemble, from its members' event counters (lattice/rules.hpp Counters), for
// summary.json:
// - over the whole run of each member (transient included): the totals over all members and per injected
//   grain. Collisions per grain say how often the restitution epsilon acts at all: it enters only the
//   mover-mover collisions (docs/sweeps.md, the validity map over epsilon);
// - over the steady window only: the same events per non-static grain and step, the rates an exchange law
//   is made of. "contacts" are the meetings of a mover with an obstacle other than a runner's stop: each
//   draws the friction once when friction is on, and ends in a friction stop, a reflection or a forced stop.
//   docs/calibration.md ("What bounds the exchange rate") reads the contact rate against the fitted gamma.
#pragma once

#include <nlohmann/json.hpp>

#include "silofill/lattice/ensemble.hpp"

namespace silofill::study {

// {"counted_over", "totals": {...}, "per_injected_grain": {...}, "elastic_fraction",
//  "steady_window": {"counted_over", "grain_steps", "totals": {...}, "per_grain_and_step": {...}}}; the
// events are "collisions" (per grain only), "elastic", "dissipative", "friction_stops", "reflections",
// "forced_stops", "contacts", "erosions", "unsupported", "runner_stops", "moves".
nlohmann::ordered_json event_counts_json(const lattice::EnsembleProfiles& ensemble);

}  // namespace silofill::study
