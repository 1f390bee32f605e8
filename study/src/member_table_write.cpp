// members.csv and members-summary.csv of `silofill run` (member_table.hpp).
#include <fmt/format.h>

#include <cstddef>
#include <string>

#include "member_table.hpp"
#include "member_table_columns.hpp"
#include "silofill/compare/atomic_file.hpp"

namespace silofill::study {
namespace {

namespace fs = std::filesystem;

std::string header_of(const std::vector<std::string>& names) {
  std::string line;
  for (const std::string& n : names) line += (line.empty() ? "" : ",") + n;
  return line + "\n";
}

// 17 significant digits: every double reads back bit for bit.
std::string number(double v) { return fmt::format("{:.17g}", v); }

std::string profile_rows(std::size_t member, const lattice::MemberProfiles& m, const std::vector<double>& x,
                         bool two_species) {
  std::string rows;
  for (std::size_t b = 0; b < x.size(); ++b) {
    rows += fmt::format("{},{},{},{},{},{},{},{},{}", member, b, number(x[b]), number(m.h[b]), number(m.R[b]),
                        number(m.J[b]), number(m.F[b]), number(m.JF[b]), number(m.R_moving[b]));
    if (two_species)
      rows += fmt::format(",{},{},{},{}", number(m.R_up[b]), number(m.J_up[b]), m.deposited[b],
                          m.deposited_up[b]);
    rows += "\n";
  }
  return rows;
}

std::string summary_row(std::size_t member, const lattice::MemberProfiles& m) {
  std::string row = fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}", member, m.samples, m.window_steps,
                                m.steady ? 1 : 0, m.reach_step, m.steady_step, m.end_step,
                                number(m.rolling_mean), number(m.rolling_cv), m.quiet_steps, m.present,
                                m.present_up, number(m.final_mean_height_rows));
  for (const lattice::Counters* c : {&m.counters, &m.window_counters})
    for (auto field : lattice::Counters::kFields) row += fmt::format(",{}", c->*field);
  return row + "\n";
}

}  // namespace

std::vector<fs::path> write_member_tables(const fs::path& dir, const lattice::EnsembleProfiles& e) {
  std::string profiles = header_of(member_profile_columns(e.two_species));
  std::string summary = header_of(member_summary_columns());
  for (std::size_t i = 0; i < e.members.size(); ++i) {
    profiles += profile_rows(i, e.members[i], e.x, e.two_species);
    summary += summary_row(i, e.members[i]);
  }
  compare::write_file_atomically(dir / kMembersFile, profiles);
  compare::write_file_atomically(dir / kMembersSummaryFile, summary);
  return {dir / kMembersFile, dir / kMembersSummaryFile};
}

}  // namespace silofill::study
