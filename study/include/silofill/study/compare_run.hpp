// `silofill compare DIR` (issue 34 item 5): the comparison of a finished `silofill run` again, from what the
// run saved in DIR (members.csv, members-summary.csv, reanalysis.json), without running the lattice: the
// scene rebuilt from its saved text and overrides (and checked against the run's checkpoint binding), the
// ensemble profiles combined from the saved members, and the run's analysis and writers (report.md,
// summary.json with "reanalysis_of", the figures but the snapshots) into OUT, default DIR/reanalysis/.
// The options change what a re-analysis may change: the profile window (which is also the joint fit's),
// the joint fit's velocity forms and closures, the bootstrap resamples and the figures. Bad input exits with kExitBadInput, naming the file and line.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <utility>

namespace silofill::study {

struct CompareOptions {
  std::filesystem::path run_dir;                 // the --out of a `silofill run`
  std::optional<std::filesystem::path> out_dir;  // default run_dir/reanalysis
  std::optional<std::string> profile_window;     // "LO:HI", fractions of L (default: the run's, 0.1:0.9)
  std::optional<int> bootstrap;                  // default: the run's resamples
  std::optional<std::string> forms;     // the joint fit's velocity forms, "constant,conservative,paper,minus"
  std::optional<std::string> closures;  // the two-species joint fit's closures, "A,B"
  bool plot = true;
  std::string command_line;
};

// "LO:HI" with 0 <= LO < HI <= 1; nothing, with `problem` set, otherwise.
std::optional<std::pair<double, double>> parse_profile_window(const std::string& text, std::string& problem);

int compare_command(const CompareOptions& options, std::ostream& out, std::ostream& err);

}  // namespace silofill::study
