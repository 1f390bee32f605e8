// `silofill continuum` (integrate a scene's surface-flow equations to the steady state) and
// `silofill bench continuum` (the work-precision study).
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "silofill/study/exit_codes.hpp"
#include "silofill/study/scene_selection.hpp"

namespace silofill::study {

struct ContinuumOptions {
  SceneSelection scene;
  std::optional<std::filesystem::path> out_dir;  // default out/<scene name>
  bool plot = true;
  int checkpoint_every = 0;       // samples per segment; DIR/checkpoint/ at every boundary (0: none)
  bool resume = false;            // continue from DIR/checkpoint/continuum.json (set by `silofill resume`)
  std::vector<std::string> args;  // the command's arguments after `silofill`, for DIR/checkpoint/resume.json
  std::string command_line;
};
int continuum_command(const ContinuumOptions& options, std::ostream& out, std::ostream& err);

struct ContinuumBenchOptions {
  SceneSelection scene;                          // the problem benchmarked (default: built-in default scene)
  std::optional<std::filesystem::path> out_dir;  // default out/bench-continuum
  int repeats = 3;                               // wall time = median of this many runs
  bool quick = false;                            // a reduced grid of tolerances and N (for tests)
  double budget_seconds = 20;  // a series (method, integrator, tolerance) stops at the first N slower than this
  std::string command_line;
};
int continuum_bench_command(const ContinuumBenchOptions& options, std::ostream& out, std::ostream& err);

}  // namespace silofill::study
