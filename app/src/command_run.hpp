// Internal: `silofill run` — lattice ensemble + continuum steady state + comparison (issue 6).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "silofill/app/commands.hpp"
#include "silofill/app/scene.hpp"
#include "silofill/compare/nonlinear_fit.hpp"

namespace silofill::app {

// What a run hands back besides its files (for reproduce): the local r(x) of a mixture and where the
// summary is. Empty vectors: one species, or no r range.
struct RunOutcome {
  std::string scene_name;
  double L = 0;
  std::filesystem::path summary_path;
  std::vector<double> x, r_local, r_local_err;
  std::vector<bool> in_range;
  compare::Measurement r;
  std::pair<double, double> r_range{0, 0};
};

struct RunOptions {
  SceneSelection scene;                          // no file: the built-in run default (mixture-small)
  std::optional<std::filesystem::path> out_dir;  // default ./silofill-out (no scene) or out/<scene name>
  std::optional<int> members, threads;
  std::optional<std::uint64_t> seed;
  int bootstrap = 200;  // resamples over members (0: none)
  bool plot = true;     // figures
  std::string command_line;
  // Instead of a file: a compiled-in scene text and the source name to record (used by reproduce).
  std::optional<std::pair<std::string_view, std::string>> scene_text;
  RunOutcome* outcome = nullptr;  // filled on success when given
  // Checkpoints of the lattice ensemble (issue 8, as for `silofill lattice`): DIR/checkpoint/members.bin
  // after every checkpoint_every finished members and on SIGINT/SIGTERM (exit 130, no output written).
  int checkpoint_every = 0;
  bool resume = false;            // continue from DIR/checkpoint/ (`silofill resume`)
  bool resume_optional = false;   // reproduce: a scene without a checkpoint simply runs
  std::vector<std::string> args;  // the command's arguments for resume.json (empty: none written)
  std::optional<std::filesystem::path> resume_file_dir;  // where resume.json goes (default: DIR)
};

int run_pipeline_command(const RunOptions& options, std::ostream& out, std::ostream& err);

// `silofill reproduce` (command_reproduce.cpp): the paper's scenes (mono, mixture-A, mixture-B; compiled
// in) at paper scale, each through run_pipeline_command into DIR/<scene>/; then DIR/report.md (the headline
// numbers of all scenes, every fitted value beside the paper's with its deviation, the model selection of
// each scene) and DIR/fig5.{png,csv,gp} (r(x) of mixtures A and B in one figure, as the paper's Fig. 5).
struct ReproduceOptions {
  std::filesystem::path out_dir = "silofill-reproduce";
  std::vector<std::string> overrides;  // applied to every scene (for quick looks and tests)
  std::optional<int> threads;
  int bootstrap = 200;
  bool plot = true;
  std::string command_line;
  int checkpoint_every = 0;       // per scene, as for run
  bool resume = false;            // scenes with a checkpoint continue from it; the others run again
  std::vector<std::string> args;  // for DIR/checkpoint/resume.json
};
int reproduce_command(const ReproduceOptions& options, std::ostream& out, std::ostream& err);
std::vector<std::pair<std::string, std::string_view>> paper_scenes();  // name, scene text

// The scene `silofill run` runs when given none: data/scenes/mixture-small.toml, compiled in.
std::string_view run_default_scene_text();
// The paper's values: data/reference/paper-values.toml, compiled in.
std::string_view paper_values_text();

}  // namespace silofill::app
