// Internal: `silofill sweep SWEEP.toml --out DIR` (issue 9; the file format in sweep_spec.hpp).
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

namespace silofill::study {

struct SweepOptions {
  std::filesystem::path file;
  std::filesystem::path out_dir;
  std::optional<int> threads;  // per process
  bool point_plots = false;    // each point's figures (off: the points' reports and summaries only)
  std::string command_line;
};

int sweep_command(const SweepOptions& options, std::ostream& out, std::ostream& err);

}  // namespace silofill::study
