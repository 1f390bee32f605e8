// Internal: the column names of members.csv and members-summary.csv (member_table.hpp), shared by the
// writer and the reader.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "silofill/lattice/rules.hpp"

namespace silofill::study {

// The names of lattice::Counters' fields, in the order of Counters::kFields.
inline constexpr std::array<const char*, 16> kCounterNames = {
    "injected", "injection_blocked", "lost",         "injected_up", "injection_blocked_up", "lost_up",
    "elastic",  "dissipative",       "friction_stops", "reflections", "forced_stops",       "full_marks",
    "moves",    "erosions",          "unsupported",  "runner_stops"};
static_assert(kCounterNames.size() == sizeof(lattice::Counters::kFields) / sizeof(lattice::Counters::kFields[0]),
              "every Counters field needs its name in members-summary.csv");

// members.csv: the per-column profiles; for two species the species columns follow.
inline std::vector<std::string> member_profile_columns(bool two_species) {
  std::vector<std::string> c = {"member", "column", "x", "h", "R", "J", "F", "JF", "R_moving"};
  if (two_species)
    for (const char* s : {"R_up", "J_up", "deposited", "deposited_up"}) c.emplace_back(s);
  return c;
}

// members-summary.csv: the per-member scalars, then counters.NAME and window.NAME.
inline std::vector<std::string> member_summary_columns() {
  std::vector<std::string> c = {"member",       "samples",    "window_steps", "steady",     "reach_step",
                                "steady_step",  "end_step",   "rolling_mean", "rolling_cv", "quiet_steps",
                                "present",      "present_up", "final_mean_height_rows"};
  for (const char* n : kCounterNames) c.push_back(std::string("counters.") + n);
  for (const char* n : kCounterNames) c.push_back(std::string("window.") + n);
  return c;
}

}  // namespace silofill::study
