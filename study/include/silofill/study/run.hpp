// The studies a scene goes through whole: `silofill run` (lattice ensemble, comparison fits with the
// bootstrap, model selection, continuum overlay, figures, report.md and summary.json; issue 6), `silofill
// plan` (a pilot that predicts what a targeted run needs) and `silofill reproduce` (the paper's scenes
// through run, and a report across them).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "silofill/compare/nonlinear_fit.hpp"
#include "silofill/study/exit_codes.hpp"
#include "silofill/study/scene_selection.hpp"

namespace silofill::study {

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
  // Accuracy targets (issue 7): "r_err=0.01", ...; the ensemble grows from --members (default 8) until
  // every standard error is at most its target, or max_members (target_ensemble.hpp).
  std::vector<std::string> targets;
  int max_members = 1000;
};

int run_pipeline_command(const RunOptions& options, std::ostream& out, std::ostream& err);

// `silofill plan [SCENE] --target NAME_err=VALUE [--pilot N] [--out DIR]` (command_plan.cpp): runs a pilot
// of N members (default 8, as a targeted run's first round), predicts from the 1/sqrt(n) law the members
// and the wall time `silofill run --target` will need (its rounds simulated), writes DIR/plan.json, and
// says how far the last plan in DIR was off if a targeted run has finished there since.
struct PlanOptions {
  RunOptions run;  // scene, --out, --threads, --bootstrap, --target (run.targets), --max-members
  int pilot = 8;
};
int plan_command(const PlanOptions& options, std::ostream& out, std::ostream& err);
// "the plan predicted N members in T s; the targeted run took ..." when DIR holds a plan.json and a
// targeted run's summary.json written after it; empty otherwise.
std::optional<std::string> plan_check(const std::filesystem::path& dir);

// `silofill reproduce` (command_reproduce.cpp): the paper's scenes (mono, mixture-A, mixture-B; compiled
// in) at paper scale, each through run_pipeline_command into DIR/<scene>/; then DIR/report.md (the headline
// numbers of all scenes, every fitted value beside the paper's with its deviation, the model selection of
// each scene) and DIR/fig5.{png,csv,gp} (r(x) of mixtures A and B in one figure, as the paper's Fig. 5).
inline constexpr int kReproduceMembers = 100;  // issue 7: the paper's scenes, 100 members each, in minutes
struct ReproduceOptions {
  std::filesystem::path out_dir = "silofill-reproduce";
  std::vector<std::string> overrides;  // applied to every scene (for quick looks and tests)
  // Members per scene: --members, else a --set lattice.members=N among the overrides, else
  // kReproduceMembers (the scene files' own 20 are what `silofill run SCENE` uses).
  std::optional<int> members;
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

}  // namespace silofill::study
