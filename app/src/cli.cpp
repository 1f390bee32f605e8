// The `silofill` command line. Parsing only: every subcommand's work is in commands.hpp.
#include "silofill/app/cli.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <iostream>

#include "man_page.hpp"
#include "shipped_data.hpp"
#include "silofill/app/commands.hpp"
#include "silofill/scene/scene.hpp"
#include "silofill/study/build_info.hpp"
#include "silofill/study/compare_run.hpp"
#include "silofill/study/lattice_checkpoint.hpp"
#include "silofill/study/output_directory.hpp"
#include "silofill/study/output_header.hpp"
#include "silofill/study/processes.hpp"
#include "silofill/study/study.hpp"

namespace silofill::app {

using study::calibrate_command;
using study::CalibrateOptions;
using study::continuum_bench_command;
using study::continuum_command;
using study::ContinuumBenchOptions;
using study::ContinuumOptions;
using study::kReproduceMembers;
using study::lattice_bench_command;
using study::lattice_command;
using study::LatticeBenchOptions;
using study::LatticeOptions;
using study::plan_command;
using study::PlanOptions;
using study::Processes;
using study::processes;
using study::read_resume_file;
using study::reproduce_command;
using study::ReproduceOptions;
using study::ResumeCommand;
using study::run_pipeline_command;
using study::RunOptions;
using study::set_replace_outputs;
using study::shell_word;
using study::sweep_command;
using study::SweepOptions;

using scene::scene_reference_markdown;

namespace {

std::string joined_command_line(int argc, const char* const* argv) {
  std::string line = "silofill";
  for (int i = 1; i < argc; ++i) line += " " + shell_word(argv[i]);
  return line;
}

// --seed: an integer in [0, 2^53], the range of lattice.seed. CLI11 would read "-1" into a uint64 as
// 2^64 - 1 (issue 17 item 13), so the text is checked before it is converted.
const CLI::Validator kSeedRange(
    [](std::string& text) -> std::string {
      std::int64_t n = 0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
      if (ec != std::errc() || end != text.data() + text.size() || n < 0 || n > (std::int64_t{1} << 53))
        return fmt::format("'{}' is not a seed (expected an integer, 0 <= seed <= 9007199254740992)", text);
      return {};
    },
    "0..2^53");

// ARGS with its --out (either spelling) replaced in place by `--out DIR`, or `--out DIR` appended. An --out
// that names DIR already (relative to CWD, where the command ran) is kept as written, so that a resumed
// run records the command line of the first.
std::vector<std::string> with_out_dir(std::vector<std::string> args, const std::filesystem::path& dir,
                                      const std::filesystem::path& cwd) {
  const auto names_dir = [&](const std::string& out) {
    std::error_code ec;
    return std::filesystem::equivalent(cwd / out, dir, ec);
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--out" && i + 1 < args.size()) {
      if (!names_dir(args[i + 1])) args[i + 1] = dir.string();
      return args;
    }
    if (args[i].rfind("--out=", 0) == 0) {
      if (!names_dir(args[i].substr(6))) args[i] = "--out=" + dir.string();
      return args;
    }
  }
  args.push_back("--out");
  args.push_back(dir.string());
  return args;
}

// A SCENE argument: a file, or the name of a shipped scene (shipped_data.hpp).
constexpr std::string_view kSceneHelp =
    "Scene: a TOML file (docs/scenes.md) or a shipped scene's name (silofill scenes lists them)";
const CLI::Validator kSceneArgument = shipped_file("scenes", "scene");

// The scene positional and its --set overrides, shared by every subcommand that runs a scene.
void add_scene_arguments(CLI::App* sub, SceneSelection& scene) {
  sub->add_option("scene", scene.file, std::string(kSceneHelp) + "; default: the built-in default scene")
      ->transform(kSceneArgument);
  sub->add_option("--set", scene.overrides, "Override a scene key, e.g. --set silo.L=300 (repeatable)")
      ->type_name("KEY=VALUE");
}

// --members and --threads of the lattice subcommands.
void add_ensemble_options(CLI::App* sub, std::optional<int>& members, std::optional<int>& threads) {
  sub->add_option("--members", members, "Ensemble size (overrides lattice.members)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--threads", threads, "Worker threads (results do not depend on it)")
      ->check(CLI::Range(1, 1024));
}

// `theory` and `run` take the same options: a scene, overrides, an output directory, --no-plot.
CLI::App* add_scene_subcommand(CLI::App& app, const std::string& name, const std::string& description,
                               TheoryOptions& options) {
  CLI::App* sub = app.add_subcommand(name, description);
  add_scene_arguments(sub, options.scene);
  sub->add_option("--out", options.out_dir, "Output directory (default out/<scene name>)");
  sub->add_flag("!--no-plot", options.plot, "Do not write DIR/profiles.png");
  return sub;
}

// Every command's options, which CLI11 fills as it parses, and the subcommand each belongs to.
struct Commands {
  CheckOptions check;
  TheoryOptions theory;
  RunOptions run;
  ReproduceOptions reproduce;
  RtOptions rt;
  std::string form_name = "paper";  // rt --form
  PlanOptions plan;
  LatticeOptions lattice;
  std::filesystem::path resume_dir;
  CalibrateOptions calibrate;
  ContinuumOptions continuum;
  ContinuumBenchOptions continuum_bench;
  LatticeBenchOptions lattice_bench;
  SweepOptions sweep;
  study::CompareOptions compare;
  bool replace_outputs = false;
  CLI::App *check_cmd = nullptr, *theory_cmd = nullptr, *run_cmd = nullptr, *reproduce_cmd = nullptr,
           *rt_cmd = nullptr, *plan_cmd = nullptr, *lattice_cmd = nullptr, *resume_cmd = nullptr,
           *calibrate_cmd = nullptr, *continuum_cmd = nullptr, *bench_continuum_cmd = nullptr,
           *bench_lattice_cmd = nullptr, *sweep_cmd = nullptr, *version_cmd = nullptr, *schema_cmd = nullptr,
           *scenes_cmd = nullptr, *man_cmd = nullptr, *compare_cmd = nullptr;
};

// The options of `silofill check FILE...`.
void add_check(CLI::App& app, Commands& c) {
  c.check_cmd =
      app.add_subcommand("check", "Validate scene files; one message per problem, exit code 2 if any");
  c.check_cmd->add_option("files", c.check.files, "Scene files (TOML) or shipped scenes' names")
      ->required()
      ->transform(shipped_file_if_named("scenes"));
  c.check_cmd->add_option("--set", c.check.overrides, "Override a scene key before validating (repeatable)")
      ->type_name("KEY=VALUE");
  c.check_cmd
      ->add_option("--for", c.check.purpose,
                   "What to check the scene for: auto (the lattice's needs too if it has a [lattice] table), "
                   "lattice, or theory (the schema only)")
      ->check(CLI::IsMember({"auto", "lattice", "theory"}))
      ->default_str("auto");
}

// The options of `silofill theory`.
void add_theory(CLI::App& app, Commands& c, const std::string& command_line) {
  c.theory.command_line = command_line;
  c.theory_cmd = add_scene_subcommand(
      app, "theory", "Write the closed-form steady-state profiles of a scene (DIR/profiles.csv)", c.theory);
}

// The options of `silofill run`.
void add_run(CLI::App& app, Commands& c, const std::string& command_line) {
  c.run.command_line = command_line;
  c.run_cmd = app.add_subcommand(
      "run",
      "The main job: lattice ensemble + continuum + comparison (fits, bootstrap, model selection, figures, "
      "DIR/report.md, DIR/summary.json); no scene: the built-in mixture-small into ./silofill-out");
  c.run_cmd->add_option("scene", c.run.scene.file, std::string(kSceneHelp) + "; default: mixture-small")
      ->transform(kSceneArgument);
  c.run_cmd
      ->add_option("--set", c.run.scene.overrides, "Override a scene key, e.g. --set silo.L=300 (repeatable)")
      ->type_name("KEY=VALUE");
  c.run_cmd->add_option(
      "--out", c.run.out_dir,
      "Output directory (default ./silofill-out without a scene, out/<scene name> with one)");
  add_ensemble_options(c.run_cmd, c.run.members, c.run.threads);
  c.run_cmd
      ->add_option("--seed", c.run.seed, "Random seed (overrides lattice.seed; also seeds the bootstrap)")
      ->check(kSeedRange);
  c.run_cmd->add_option("--bootstrap", c.run.bootstrap,
                        "Bootstrap resamples over members (0: none; default 200)");
  c.run_cmd->add_flag("!--no-plot", c.run.plot, "Do not write the figures");
  c.run_cmd
      ->add_option("--checkpoint-every", c.run.checkpoint_every,
                   "Write DIR/checkpoint/ after every N finished members (SIGINT/SIGTERM always write one)")
      ->check(CLI::NonNegativeNumber);
  c.run_cmd
      ->add_option("--target", c.run.targets,
                   "Run members until a standard error is reached, e.g. --target r_err=0.01 (also "
                   "theta_rep_deg_err, gamma_err, v0_err, a_err, lambda_paper_err, ...; repeatable)")
      ->type_name("NAME_err=VALUE");
  c.run_cmd
      ->add_option("--max-members", c.run.max_members,
                   "With --target: the most members to run (default 1000)")
      ->check(CLI::Range(2, 1000000));
  c.run_cmd->add_flag("--resume", c.run.resume, "Continue from DIR/checkpoint/ (used by `silofill resume`)")
      ->group("");  // hidden
}

// The options of `silofill reproduce`.
void add_reproduce(CLI::App& app, Commands& c, const std::string& command_line) {
  c.reproduce.command_line = command_line;
  c.reproduce_cmd = app.add_subcommand(
      "reproduce",
      "Run the paper's scenes (mono, mixture-A, mixture-B) at paper scale: DIR/<scene>/ and DIR/report.md");
  c.reproduce_cmd->add_option("--out", c.reproduce.out_dir,
                              "Output directory (default ./silofill-reproduce)");
  c.reproduce_cmd->add_option("--set", c.reproduce.overrides, "Override a key of every scene (repeatable)")
      ->type_name("KEY=VALUE");
  c.reproduce_cmd
      ->add_option(
          "--members", c.reproduce.members,
          fmt::format("Members per scene (default {}, or --set lattice.members=N)", kReproduceMembers))
      ->check(CLI::Range(2, 100000));
  c.reproduce_cmd
      ->add_option("--threads", c.reproduce.threads, "Worker threads (results do not depend on it)")
      ->check(CLI::Range(1, 1024));
  c.reproduce_cmd->add_option("--bootstrap", c.reproduce.bootstrap,
                              "Bootstrap resamples over members (default 200)");
  c.reproduce_cmd->add_flag("!--no-plot", c.reproduce.plot, "Do not write the figures");
  c.reproduce_cmd
      ->add_option("--checkpoint-every", c.reproduce.checkpoint_every,
                   "Per scene: write DIR/<scene>/checkpoint/ after every N finished members (SIGINT/SIGTERM "
                   "always write one)")
      ->check(CLI::NonNegativeNumber);
  c.reproduce_cmd
      ->add_flag("--resume", c.reproduce.resume, "Continue from DIR/checkpoint/ (used by `silofill resume`)")
      ->group("");  // hidden
}

// The options of `silofill rt`.
void add_rt(CLI::App& app, Commands& c, const std::string& command_line) {
  c.rt.command_line = command_line;
  c.rt_cmd = app.add_subcommand("rt",
                                "Solve the implicit R_t(x) equation R + s A ln(R v0/Q) = Q x/(v0 L), A = "
                                "lambda Q/(v0 L gamma); CSV x,R,status");
  c.rt_cmd->add_option("--Q", c.rt.Q, "Feed, particles per step (> 0)")->required();
  c.rt_cmd->add_option("--L", c.rt.L, "Silo width, lattice constants (> 0)")->required();
  c.rt_cmd->add_option("--v0", c.rt.v0, "Rolling velocity at theta_rep (> 0)")->required();
  c.rt_cmd->add_option("--lambda", c.rt.lambda, "Velocity correction dv/dtheta (any sign)")->required();
  c.rt_cmd->add_option("--gamma", c.rt.gamma, "Exchange rate (> 0)")->required();
  c.rt_cmd->add_option("--x", c.rt.x, "Comma-separated positions in (0, L]");
  c.rt_cmd->add_option("--range", c.rt.range, "Linear range a:b:n (n points from a to b)");
  c.rt_cmd->add_option("--logrange", c.rt.logrange, "Geometric range a:b:n (a, b > 0)");
  c.rt_cmd
      ->add_option("--form", c.form_name, "paper (s = +1, default) | minus (s = -1) | conservative (linear)")
      ->check(CLI::IsMember({"paper", "minus", "conservative"}));
  c.rt_cmd->add_flag("!--no-comments", c.rt.comments, "Omit the '# ' parameter lines before the header");
}

// The options of `silofill plan`.
void add_plan(CLI::App& app, Commands& c, const std::string& command_line) {
  c.plan.run.command_line = command_line;
  c.plan_cmd = app.add_subcommand(
      "plan", "Predict the members and wall time `silofill run --target` needs, from a short pilot");
  c.plan_cmd
      ->add_option("scene", c.plan.run.scene.file,
                   std::string(kSceneHelp) + "; default: the run default, mixture-small")
      ->transform(kSceneArgument);
  c.plan_cmd->add_option("--set", c.plan.run.scene.overrides, "Override a scene key (repeatable)");
  c.plan_cmd->add_option("--out", c.plan.run.out_dir, "The run's output directory (plan.json goes there)");
  c.plan_cmd->add_option("--target", c.plan.run.targets, "e.g. --target r_err=0.01 (repeatable)")
      ->type_name("NAME_err=VALUE")
      ->required();
  c.plan_cmd->add_option("--pilot", c.plan.pilot,
                         "Members of the pilot (default 8, a targeted run's first round)");
  c.plan_cmd->add_option("--threads", c.plan.run.threads, "Worker threads (the prediction is for this many)");
  c.plan_cmd->add_option("--bootstrap", c.plan.run.bootstrap,
                         "Bootstrap resamples, as for run (default 200)");
  c.plan_cmd->add_option("--max-members", c.plan.run.max_members, "As for run (default 1000)")
      ->check(CLI::Range(2, 1000000));
  c.plan_cmd->add_option("--seed", c.plan.run.seed, "Random seed (overrides lattice.seed)")
      ->check(kSeedRange);
}

// The options of `silofill lattice`.
void add_lattice(CLI::App& app, Commands& c, const std::string& command_line) {
  c.lattice.command_line = command_line;
  c.lattice_cmd = app.add_subcommand(
      "lattice", "Fill a silo with the granular lattice gas; ensemble profiles, summary and snapshot");
  add_scene_arguments(c.lattice_cmd, c.lattice.scene);
  c.lattice_cmd->add_option("--out", c.lattice.out_dir, "Output directory (default out/<scene name>)");
  add_ensemble_options(c.lattice_cmd, c.lattice.members, c.lattice.threads);
  c.lattice_cmd->add_option("--seed", c.lattice.seed, "Random seed (overrides lattice.seed)")
      ->check(kSeedRange);
  c.lattice_cmd->add_flag("!--no-plot", c.lattice.plot, "Do not write DIR/snapshot.png and DIR/profiles.png");
  c.lattice_cmd
      ->add_option("--checkpoint-every", c.lattice.checkpoint_every,
                   "Write DIR/checkpoint/ after every N finished members (SIGINT/SIGTERM always write one)")
      ->check(CLI::NonNegativeNumber);
  c.lattice_cmd
      ->add_flag("--resume", c.lattice.resume, "Continue from DIR/checkpoint/ (used by `silofill resume`)")
      ->group("");  // hidden
}

// The options of `silofill resume DIR`.
void add_resume(CLI::App& app, Commands& c) {
  c.resume_cmd = app.add_subcommand(
      "resume",
      "Continue an interrupted `silofill lattice` or `silofill continuum` run from DIR/checkpoint/ "
      "(byte-identical outputs)");
  c.resume_cmd->add_option("dir", c.resume_dir, "Output directory of the interrupted run")
      ->required()
      ->check(CLI::ExistingDirectory);
}

// The options of `silofill calibrate`.
void add_calibrate(CLI::App& app, Commands& c, const std::string& command_line) {
  c.calibrate.command_line = command_line;
  c.calibrate_cmd = app.add_subcommand(
      "calibrate", "Sweep the friction mu of a one-species scene and measure the angle of repose");
  add_scene_arguments(c.calibrate_cmd, c.calibrate.scene);
  c.calibrate_cmd->add_option("--mu", c.calibrate.mu, "Comma-separated friction values (default 0.05..0.5)")
      ->delimiter(',');
  c.calibrate_cmd
      ->add_option("--sizes", c.calibrate.sizes,
                   "Comma-separated silo widths L to measure the curve at, particles scaled with L^2 "
                   "(default: the scene's L); reports the spread of theta over the sizes")
      ->delimiter(',');
  c.calibrate_cmd->add_option(
      "--angle", c.calibrate.angle_deg,
      "Solve the measured curve for the mu that gives this angle (degrees), with its error");
  c.calibrate_cmd->add_option(
      "--psi", c.calibrate.psi,
      "With --mu-up: solve for the mu_dn whose angle is psi (radians) below theta(mu_up)");
  c.calibrate_cmd->add_option("--mu-up", c.calibrate.mu_up, "The sticky species' friction, for --psi");
  add_ensemble_options(c.calibrate_cmd, c.calibrate.members, c.calibrate.threads);
  c.calibrate_cmd->add_option("--out", c.calibrate.out_dir, "Output directory (default out/calibration)");
}

// The options of `silofill continuum`.
void add_continuum(CLI::App& app, Commands& c, const std::string& command_line) {
  c.continuum.command_line = command_line;
  c.continuum_cmd = app.add_subcommand(
      "continuum", "Integrate the surface-flow equations of a scene to the steady state (SUNDIALS)");
  add_scene_arguments(c.continuum_cmd, c.continuum.scene);
  c.continuum_cmd->add_option("--out", c.continuum.out_dir, "Output directory (default out/<scene name>)");
  c.continuum_cmd->add_flag("!--no-plot", c.continuum.plot, "Do not write DIR/profiles.png");
  c.continuum_cmd
      ->add_option(
          "--checkpoint-every", c.continuum.checkpoint_every,
          "Restart the integrator and write DIR/checkpoint/ every N samples (resumable; transient only)")
      ->check(CLI::NonNegativeNumber);
  c.continuum_cmd
      ->add_flag("--resume", c.continuum.resume, "Continue from DIR/checkpoint/ (used by `silofill resume`)")
      ->group("");  // hidden
}

// The options of `silofill bench continuum|lattice`.
void add_bench(CLI::App& app, Commands& c, const std::string& command_line) {
  auto* bench_cmd = app.add_subcommand("bench", "What accuracy costs in time");
  bench_cmd->require_subcommand(1);
  c.continuum_bench.command_line = command_line;
  c.bench_continuum_cmd =
      bench_cmd->add_subcommand("continuum", "Work-precision study of the continuum integrators (CSV + PNG)");
  add_scene_arguments(c.bench_continuum_cmd, c.continuum_bench.scene);
  c.bench_continuum_cmd->add_option("--out", c.continuum_bench.out_dir,
                                    "Output directory (default out/bench-continuum)");
  c.bench_continuum_cmd
      ->add_option("--repeats", c.continuum_bench.repeats, "Runs per point (median wall time)")
      ->check(CLI::Range(1, 100));
  c.bench_continuum_cmd->add_flag("--quick", c.continuum_bench.quick, "A reduced grid (for tests)");
  c.bench_continuum_cmd
      ->add_option("--budget", c.continuum_bench.budget_seconds,
                   "Seconds per point: a series stops growing N after the first point slower than this")
      ->check(CLI::PositiveNumber);
  c.lattice_bench.run.command_line = command_line;
  c.bench_lattice_cmd = bench_cmd->add_subcommand(
      "lattice", "Error against time of the lattice estimates: ensemble size, run length, systematic shifts");
  c.bench_lattice_cmd
      ->add_option("scene", c.lattice_bench.run.scene.file,
                   std::string(kSceneHelp) + "; default: the run default, mixture-small")
      ->transform(kSceneArgument);
  c.bench_lattice_cmd->add_option("--set", c.lattice_bench.run.scene.overrides,
                                  "Override a scene key (repeatable)");
  c.bench_lattice_cmd->add_option("--out", c.lattice_bench.run.out_dir,
                                  "Output directory (default out/bench-lattice)");
  c.bench_lattice_cmd
      ->add_option("--threads", c.lattice_bench.run.threads, "Worker threads (the times are for this many)")
      ->check(CLI::Range(1, 4096));
  c.bench_lattice_cmd->add_option("--bootstrap", c.lattice_bench.run.bootstrap,
                                  "Bootstrap resamples, as for run (default 200)");
  c.bench_lattice_cmd->add_option("--seed", c.lattice_bench.run.seed, "Random seed (overrides lattice.seed)")
      ->check(kSeedRange);
  c.bench_lattice_cmd->add_option("--max-members", c.lattice_bench.max_members,
                                  "The ensemble-size series: 4, 8, ... this many members (default 64)");
  c.bench_lattice_cmd->add_option("--length-members", c.lattice_bench.length_members,
                                  "Members per run length: 1/2, 1, 2, 4 x lattice.particles (default 8)");
  c.bench_lattice_cmd->add_option("--systematic-members", c.lattice_bench.systematic_members,
                                  "Members per systematic variant (default 16)");
  c.bench_lattice_cmd
      ->add_option(
          "--systematic", c.lattice_bench.systematics,
          "A systematic variant NAME:table.key=value[,...] (repeatable; default: finite L, transient, "
          "rule variant)")
      ->type_name("NAME:KEY=VALUE,...");
  c.bench_lattice_cmd->add_flag("--quick", c.lattice_bench.quick,
                                "Run lengths 1, 2 x, and 16 / 4 / 4 members where the counts are not given "
                                "(for tests)");
}

// The options of `silofill compare DIR`.
void add_compare(CLI::App& app, Commands& c, const std::string& command_line) {
  c.compare.command_line = command_line;
  c.compare_cmd = app.add_subcommand(
      "compare",
      "Analyse a finished `silofill run` again from its saved members (DIR/members.csv), without re-running "
      "the lattice");
  c.compare_cmd->add_option("dir", c.compare.run_dir, "Output directory of the `silofill run`")->required();
  c.compare_cmd->add_option("--out", c.compare.out_dir, "Output directory (default DIR/reanalysis)");
  c.compare_cmd
      ->add_option("--profile-window", c.compare.profile_window,
                   "The profile window and the joint fit's, fractions of L (default 0.1:0.9)")
      ->type_name("LO:HI");
  c.compare_cmd->add_option("--bootstrap", c.compare.bootstrap,
                            "Bootstrap resamples over members (0: none; default: the run's)");
  c.compare_cmd
      ->add_option("--forms", c.compare.forms,
                   "The joint fit's velocity forms, one species (default constant,conservative,paper,minus)")
      ->type_name("LIST");
  c.compare_cmd
      ->add_option("--closures", c.compare.closures, "The joint fit's closures, two species (default A,B)")
      ->type_name("LIST");
  c.compare_cmd->add_flag("!--no-plot", c.compare.plot, "Do not write the figures");
}

// The options of `silofill sweep`.
void add_sweep(CLI::App& app, Commands& c, const std::string& command_line) {
  c.sweep.command_line = command_line;
  c.sweep_cmd = app.add_subcommand(
      "sweep", "Run a grid of scenes (SWEEP.toml) into DIR/pNNNN/, restartable, serially or over MPI ranks");
  c.sweep_cmd
      ->add_option("sweep", c.sweep.file,
                   "Sweep: a TOML file ([sweep] and [[axis]] tables) or a shipped sweep's name (silofill "
                   "scenes lists them)")
      ->required()
      ->transform(shipped_file("sweeps", "sweep"));
  c.sweep_cmd->add_option("--out", c.sweep.out_dir, "Output directory")->required();
  c.sweep_cmd->add_option("--threads", c.sweep.threads, "Worker threads per process")
      ->check(CLI::Range(1, 4096));
  c.sweep_cmd->add_flag("--point-plots", c.sweep.point_plots, "Write every point's figures too");
}

// `silofill version`, `scene-doc`, `scenes` and `man-page`, which take no options.
void add_misc(CLI::App& app, Commands& c) {
  c.version_cmd = app.add_subcommand("version", "Print the version, git commit and library versions");
  c.schema_cmd = app.add_subcommand("scene-doc", "Print the scene-format reference (docs/scenes.md)");
  c.scenes_cmd = app.add_subcommand(
      "scenes", "List the shipped scenes and sweeps, by the names `silofill run NAME` and `sweep NAME` take");
  c.man_cmd = app.add_subcommand("man-page", "Print the manual page silofill(1) (roff), as installed");
}

// Every command with --out: --replace clears a DIR that holds another command's outputs
// (output_directory.hpp).
void add_replace_flags(CLI::App& app, Commands& c) {
  std::vector<CLI::App*> with_out;
  for (CLI::App* sub : app.get_subcommands({})) {
    with_out.push_back(sub);
    for (CLI::App* nested : sub->get_subcommands({})) with_out.push_back(nested);
  }
  for (CLI::App* sub : with_out)
    if (sub->get_option_no_throw("--out"))
      sub->add_flag("--replace", c.replace_outputs,
                    "Remove the outputs of another command from DIR first, instead of refusing it");
}

// `silofill resume DIR`: the command of DIR/checkpoint/resume.json again, with --resume.
int resume_command(const std::filesystem::path& resume_dir) {
  std::optional<ResumeCommand> again = read_resume_file(resume_dir, std::cerr);
  if (!again) return kExitBadInput;
  // The run continues in the directory that holds the checkpoint, wherever it was written first: a
  // copied checkpoint must not resume into (and overwrite) the original --out (issue 17 item 7).
  std::error_code abs_ec;
  again->args = with_out_dir(again->args, std::filesystem::absolute(resume_dir, abs_ec), again->cwd);
  // The command runs again where it ran first (its scene and --out paths may be relative).
  std::error_code ec;
  std::filesystem::current_path(again->cwd, ec);
  if (ec) {
    fmt::print(std::cerr, "silofill resume: cannot enter {}: {}\n", again->cwd.string(), ec.message());
    return kExitBadInput;
  }
  std::vector<const char*> args{"silofill"};
  for (const std::string& a : again->args) args.push_back(a.c_str());
  args.push_back("--resume");
  return run_cli(static_cast<int>(args.size()), args.data());
}

// The one command parsed, run with its options.
int dispatch(CLI::App& app, Commands& c) {
  if (c.check_cmd->parsed()) return check_command(c.check, std::cout, std::cerr);
  if (c.sweep_cmd->parsed()) return sweep_command(c.sweep, std::cout, std::cerr);
  if (c.theory_cmd->parsed()) return theory_command(c.theory, std::cout, std::cerr);
  if (c.run_cmd->parsed()) return run_pipeline_command(c.run, std::cout, std::cerr);
  if (c.compare_cmd->parsed()) return study::compare_command(c.compare, std::cout, std::cerr);
  if (c.reproduce_cmd->parsed()) return reproduce_command(c.reproduce, std::cout, std::cerr);
  if (c.plan_cmd->parsed()) return plan_command(c.plan, std::cout, std::cerr);
  if (c.rt_cmd->parsed()) {
    c.rt.form = *continuum::rt_form_from_string(c.form_name);
    return rt_command(c.rt, std::cout, std::cerr);
  }
  if (c.lattice_cmd->parsed()) return lattice_command(c.lattice, std::cout, std::cerr);
  if (c.resume_cmd->parsed()) return resume_command(c.resume_dir);
  if (c.calibrate_cmd->parsed()) return calibrate_command(c.calibrate, std::cout, std::cerr);
  if (c.continuum_cmd->parsed()) return continuum_command(c.continuum, std::cout, std::cerr);
  if (c.bench_continuum_cmd->parsed())
    return continuum_bench_command(c.continuum_bench, std::cout, std::cerr);
  if (c.bench_lattice_cmd->parsed()) return lattice_bench_command(c.lattice_bench, std::cout, std::cerr);
  if (c.version_cmd->parsed()) return version_command(std::cout);
  if (c.scenes_cmd->parsed()) return scenes_command(std::cout, std::cerr);
  if (c.man_cmd->parsed()) {
    std::cout << man_page(app, study::version());
    return kExitOk;
  }
  if (c.schema_cmd->parsed()) {
    std::cout << scene_reference_markdown();
    return kExitOk;
  }
  return kExitBadInput;
}

}  // namespace

int run_cli(int argc, const char* const* argv) {
  CLI::App app{"silofill: theory-versus-simulation of granular silo filling (Karolyi et al. 1998)",
               "silofill"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("silofill version: see `silofill version`"));
  const std::string command_line = joined_command_line(argc, argv);
  Commands c;
  add_check(app, c);
  add_theory(app, c, command_line);
  add_run(app, c, command_line);
  add_reproduce(app, c, command_line);
  add_rt(app, c, command_line);
  add_plan(app, c, command_line);
  add_lattice(app, c, command_line);
  for (int i = 1; i < argc; ++i)
    if (std::string_view(argv[i]) != "--resume") c.lattice.args.emplace_back(argv[i]);
  add_resume(app, c);
  add_calibrate(app, c, command_line);
  add_continuum(app, c, command_line);
  c.continuum.args = c.lattice.args;
  c.run.args = c.lattice.args;
  c.reproduce.args = c.lattice.args;
  add_bench(app, c, command_line);
  add_sweep(app, c, command_line);
  add_compare(app, c, command_line);
  add_misc(app, c);
  add_replace_flags(app, c);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  set_replace_outputs(c.replace_outputs);

  // Across MPI processes only the commands that share one ensemble's members run (processes.hpp); any
  // other would run whole on every rank, each writing the same files.
  if (const Processes procs = processes();
      procs.size > 1 &&
      !((c.run_cmd->parsed() && c.run.targets.empty()) || c.lattice_cmd->parsed() || c.sweep_cmd->parsed())) {
    if (procs.root())
      fmt::print(std::cerr,
                 "silofill: across {} MPI processes only `silofill run` (without --target) and `silofill "
                 "lattice` share their ensemble, and `silofill sweep` its points; run this command with one "
                 "process\n",
                 procs.size);
    return kExitBadInput;
  }
  return dispatch(app, c);
}

}  // namespace silofill::app
