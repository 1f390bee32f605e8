// Internal: the per-member profiles of `silofill run` in DIR, for a re-analysis without re-running
// (`silofill compare`, issue 34 item 5). Two CSV files, each with a header row of column names on its first
// line (no comment lines), doubles in 17 significant digits so that they read back bit for bit:
//   members.csv          one row per (member, column): member, column, x, h, R, J, F, JF, R_moving, and for
//                        two species R_up, J_up, deposited, deposited_up;
//   members-summary.csv  one row per member: its scalars (samples, window_steps, steady, reach_step,
//                        steady_step, end_step, rolling_mean, rolling_cv, quiet_steps, present, present_up,
//                        final_mean_height_rows) and its event counters over the run (counters.NAME) and the
//                        steady window (window.NAME).
// Not saved: the final snapshots (fig2a, fig2b) and the quiet runs' histogram, which no analysis reads.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <vector>

#include "silofill/lattice/ensemble.hpp"

namespace silofill::study {

inline constexpr const char* kMembersFile = "members.csv";
inline constexpr const char* kMembersSummaryFile = "members-summary.csv";

// "FILE:LINE: what is wrong (expected ...)".
struct MemberTableError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Writes both files into dir (atomically); returns their paths.
std::vector<std::filesystem::path> write_member_tables(const std::filesystem::path& dir,
                                                       const lattice::EnsembleProfiles& e);

// The members of both files in dir, for an ensemble of `members` members of `columns` columns (two_species:
// the species columns must be there). Throws MemberTableError.
std::vector<lattice::MemberProfiles> read_member_tables(const std::filesystem::path& dir, int members,
                                                        int columns, bool two_species);

}  // namespace silofill::study
