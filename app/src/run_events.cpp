#include "run_events.hpp"

#include <cstdint>
#include <limits>

namespace silofill::app {

nlohmann::ordered_json event_counts_json(const lattice::EnsembleProfiles& e) {
  lattice::Counters t;
  for (const lattice::MemberProfiles& m : e.members) {
    const lattice::Counters& c = m.counters;
    t.injected += c.injected;
    t.elastic += c.elastic;
    t.dissipative += c.dissipative;
    t.friction_stops += c.friction_stops;
    t.reflections += c.reflections;
    t.forced_stops += c.forced_stops;
    t.moves += c.moves;
  }
  const double n =
      t.injected > 0 ? static_cast<double>(t.injected) : std::numeric_limits<double>::quiet_NaN();
  const std::int64_t collisions = t.elastic + t.dissipative;
  nlohmann::ordered_json j;
  j["counted_over"] = "every step of every member, the transient included";
  j["totals"] = {{"injected", t.injected},
                 {"elastic", t.elastic},
                 {"dissipative", t.dissipative},
                 {"friction_stops", t.friction_stops},
                 {"reflections", t.reflections},
                 {"forced_stops", t.forced_stops},
                 {"moves", t.moves}};
  auto per = [&](std::int64_t v) {
    return t.injected > 0 ? nlohmann::ordered_json(static_cast<double>(v) / n)
                          : nlohmann::ordered_json(nullptr);
  };
  j["per_injected_grain"] = {{"collisions", per(collisions)},
                             {"elastic", per(t.elastic)},
                             {"dissipative", per(t.dissipative)},
                             {"friction_stops", per(t.friction_stops)},
                             {"reflections", per(t.reflections)},
                             {"forced_stops", per(t.forced_stops)},
                             {"moves", per(t.moves)}};
  j["elastic_fraction"] =
      collisions > 0
          ? nlohmann::ordered_json(static_cast<double>(t.elastic) / static_cast<double>(collisions))
          : nlohmann::ordered_json(nullptr);
  return j;
}

}  // namespace silofill::app
