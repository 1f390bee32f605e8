#include "run_events.hpp"

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace silofill::study {
namespace {

using Json = nlohmann::ordered_json;

lattice::Counters sum(const lattice::EnsembleProfiles& e, bool window) {
  lattice::Counters t;
  for (const lattice::MemberProfiles& m : e.members) t += window ? m.window_counters : m.counters;
  return t;
}

std::vector<std::pair<const char*, std::int64_t>> events(const lattice::Counters& t) {
  return {{"elastic", t.elastic},
          {"dissipative", t.dissipative},
          {"friction_stops", t.friction_stops},
          {"reflections", t.reflections},
          {"forced_stops", t.forced_stops},
          {"contacts", t.friction_stops + t.reflections + t.forced_stops},
          {"erosions", t.erosions},
          {"unsupported", t.unsupported},
          {"runner_stops", t.runner_stops},
          {"moves", t.moves}};
}

// The events' totals and their rates per `n` (null when n is not positive).
std::pair<Json, Json> totals_and_rates(const lattice::Counters& t, double n) {
  Json totals, rates;
  auto rate = [&](std::int64_t v) { return n > 0 ? Json(static_cast<double>(v) / n) : Json(nullptr); };
  rates["collisions"] = rate(t.elastic + t.dissipative);
  for (const auto& [name, v] : events(t)) {
    totals[name] = v;
    rates[name] = rate(v);
  }
  return {totals, rates};
}

Json window_json(const lattice::EnsembleProfiles& e) {
  double grain_steps = 0;
  for (const lattice::MemberProfiles& m : e.members)
    grain_steps += m.rolling_mean * static_cast<double>(m.window_steps);
  const auto [totals, rates] = totals_and_rates(sum(e, true), grain_steps);
  Json j;
  j["counted_over"] =
      "the steady window of each steady member; rates per non-static grain (rolling, resting unsupported or "
      "in free flight) and step";
  j["grain_steps"] = grain_steps;
  j["totals"] = totals;
  j["per_grain_and_step"] = rates;
  return j;
}

}  // namespace

Json event_counts_json(const lattice::EnsembleProfiles& e) {
  const lattice::Counters t = sum(e, false);
  const double n =
      t.injected > 0 ? static_cast<double>(t.injected) : std::numeric_limits<double>::quiet_NaN();
  const std::int64_t collisions = t.elastic + t.dissipative;
  auto [totals, per_grain] = totals_and_rates(t, n);
  Json j;
  j["counted_over"] = "every step of every member, the transient included";
  totals["injected"] = t.injected;
  j["totals"] = totals;
  j["per_injected_grain"] = per_grain;
  j["elastic_fraction"] =
      collisions > 0 ? Json(static_cast<double>(t.elastic) / static_cast<double>(collisions)) : Json(nullptr);
  j["steady_window"] = window_json(e);
  return j;
}

}  // namespace silofill::study
