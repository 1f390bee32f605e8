// The `silofill` command line. Parsing only: every subcommand's work is in commands.hpp.
#include "silofill/app/cli.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <iostream>

#include "silofill/app/commands.hpp"
#include "silofill/scene/scene.hpp"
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

// The scene positional and its --set overrides, shared by every subcommand that runs a scene.
void add_scene_arguments(CLI::App* sub, SceneSelection& scene) {
  sub->add_option("scene", scene.file,
                  "Scene file (TOML, see docs/scenes.md); default: the built-in default scene")
      ->check(CLI::ExistingFile);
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

}  // namespace

int run_cli(int argc, const char* const* argv) {
  CLI::App app{"silofill: theory-versus-simulation of granular silo filling (Karolyi et al. 1998)",
               "silofill"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("silofill version: see `silofill version`"));
  const std::string command_line = joined_command_line(argc, argv);

  CheckOptions check;
  auto* check_cmd =
      app.add_subcommand("check", "Validate scene files; one message per problem, exit code 2 if any");
  check_cmd->add_option("files", check.files, "Scene files (TOML)")->required();
  check_cmd->add_option("--set", check.overrides, "Override a scene key before validating (repeatable)")
      ->type_name("KEY=VALUE");
  check_cmd
      ->add_option("--for", check.purpose,
                   "What to check the scene for: auto (the lattice's needs too if it has a [lattice] table), "
                   "lattice, or theory (the schema only)")
      ->check(CLI::IsMember({"auto", "lattice", "theory"}))
      ->default_str("auto");

  TheoryOptions theory;
  theory.command_line = command_line;
  auto* theory_cmd = add_scene_subcommand(
      app, "theory", "Write the closed-form steady-state profiles of a scene (DIR/profiles.csv)", theory);

  RunOptions run;
  run.command_line = command_line;
  auto* run_cmd = app.add_subcommand(
      "run",
      "The main job: lattice ensemble + continuum + comparison (fits, bootstrap, model selection, figures, "
      "DIR/report.md, DIR/summary.json); no scene: the built-in mixture-small into ./silofill-out");
  run_cmd
      ->add_option("scene", run.scene.file, "Scene file (TOML, see docs/scenes.md); default: mixture-small")
      ->check(CLI::ExistingFile);
  run_cmd
      ->add_option("--set", run.scene.overrides, "Override a scene key, e.g. --set silo.L=300 (repeatable)")
      ->type_name("KEY=VALUE");
  run_cmd->add_option("--out", run.out_dir,
                      "Output directory (default ./silofill-out without a scene, out/<scene name> with one)");
  add_ensemble_options(run_cmd, run.members, run.threads);
  run_cmd->add_option("--seed", run.seed, "Random seed (overrides lattice.seed; also seeds the bootstrap)")
      ->check(kSeedRange);
  run_cmd->add_option("--bootstrap", run.bootstrap,
                      "Bootstrap resamples over members (0: none; default 200)");
  run_cmd->add_flag("!--no-plot", run.plot, "Do not write the figures");
  run_cmd
      ->add_option("--checkpoint-every", run.checkpoint_every,
                   "Write DIR/checkpoint/ after every N finished members (SIGINT/SIGTERM always write one)")
      ->check(CLI::NonNegativeNumber);
  run_cmd
      ->add_option("--target", run.targets,
                   "Run members until a standard error is reached, e.g. --target r_err=0.01 (also "
                   "theta_rep_deg_err, gamma_err, v0_err, a_err, lambda_paper_err, ...; repeatable)")
      ->type_name("NAME_err=VALUE");
  run_cmd
      ->add_option("--max-members", run.max_members, "With --target: the most members to run (default 1000)")
      ->check(CLI::Range(2, 1000000));
  run_cmd->add_flag("--resume", run.resume, "Continue from DIR/checkpoint/ (used by `silofill resume`)")
      ->group("");  // hidden

  ReproduceOptions reproduce;
  reproduce.command_line = command_line;
  auto* reproduce_cmd = app.add_subcommand(
      "reproduce",
      "Run the paper's scenes (mono, mixture-A, mixture-B) at paper scale: DIR/<scene>/ and DIR/report.md");
  reproduce_cmd->add_option("--out", reproduce.out_dir, "Output directory (default ./silofill-reproduce)");
  reproduce_cmd->add_option("--set", reproduce.overrides, "Override a key of every scene (repeatable)")
      ->type_name("KEY=VALUE");
  reproduce_cmd
      ->add_option(
          "--members", reproduce.members,
          fmt::format("Members per scene (default {}, or --set lattice.members=N)", kReproduceMembers))
      ->check(CLI::Range(2, 100000));
  reproduce_cmd->add_option("--threads", reproduce.threads, "Worker threads (results do not depend on it)")
      ->check(CLI::Range(1, 1024));
  reproduce_cmd->add_option("--bootstrap", reproduce.bootstrap,
                            "Bootstrap resamples over members (default 200)");
  reproduce_cmd->add_flag("!--no-plot", reproduce.plot, "Do not write the figures");
  reproduce_cmd
      ->add_option("--checkpoint-every", reproduce.checkpoint_every,
                   "Per scene: write DIR/<scene>/checkpoint/ after every N finished members (SIGINT/SIGTERM "
                   "always write one)")
      ->check(CLI::NonNegativeNumber);
  reproduce_cmd
      ->add_flag("--resume", reproduce.resume, "Continue from DIR/checkpoint/ (used by `silofill resume`)")
      ->group("");  // hidden

  RtOptions rt;
  rt.command_line = command_line;
  auto* rt_cmd = app.add_subcommand("rt",
                                    "Solve the implicit R_t(x) equation R + s A ln(R v0/Q) = Q x/(v0 L), A = "
                                    "lambda Q/(v0 L gamma); CSV x,R,status");
  rt_cmd->add_option("--Q", rt.Q, "Feed, particles per step (> 0)")->required();
  rt_cmd->add_option("--L", rt.L, "Silo width, lattice constants (> 0)")->required();
  rt_cmd->add_option("--v0", rt.v0, "Rolling velocity at theta_rep (> 0)")->required();
  rt_cmd->add_option("--lambda", rt.lambda, "Velocity correction dv/dtheta (any sign)")->required();
  rt_cmd->add_option("--gamma", rt.gamma, "Exchange rate (> 0)")->required();
  rt_cmd->add_option("--x", rt.x, "Comma-separated positions in (0, L]");
  rt_cmd->add_option("--range", rt.range, "Linear range a:b:n (n points from a to b)");
  rt_cmd->add_option("--logrange", rt.logrange, "Geometric range a:b:n (a, b > 0)");
  std::string form_name = "paper";
  rt_cmd->add_option("--form", form_name, "paper (s = +1, default) | minus (s = -1) | conservative (linear)")
      ->check(CLI::IsMember({"paper", "minus", "conservative"}));
  rt_cmd->add_flag("!--no-comments", rt.comments, "Omit the '# ' parameter lines before the header");

  LatticeOptions lattice;
  lattice.command_line = command_line;
  PlanOptions plan;
  plan.run.command_line = command_line;
  auto* plan_cmd = app.add_subcommand(
      "plan", "Predict the members and wall time `silofill run --target` needs, from a short pilot");
  plan_cmd->add_option("scene", plan.run.scene.file, "Scene file (default: the run default, mixture-small)")
      ->check(CLI::ExistingFile);
  plan_cmd->add_option("--set", plan.run.scene.overrides, "Override a scene key (repeatable)");
  plan_cmd->add_option("--out", plan.run.out_dir, "The run's output directory (plan.json goes there)");
  plan_cmd->add_option("--target", plan.run.targets, "e.g. --target r_err=0.01 (repeatable)")
      ->type_name("NAME_err=VALUE")
      ->required();
  plan_cmd->add_option("--pilot", plan.pilot,
                       "Members of the pilot (default 8, a targeted run's first round)");
  plan_cmd->add_option("--threads", plan.run.threads, "Worker threads (the prediction is for this many)");
  plan_cmd->add_option("--bootstrap", plan.run.bootstrap, "Bootstrap resamples, as for run (default 200)");
  plan_cmd->add_option("--max-members", plan.run.max_members, "As for run (default 1000)")
      ->check(CLI::Range(2, 1000000));
  plan_cmd->add_option("--seed", plan.run.seed, "Random seed (overrides lattice.seed)")->check(kSeedRange);

  auto* lattice_cmd = app.add_subcommand(
      "lattice", "Fill a silo with the granular lattice gas; ensemble profiles, summary and snapshot");
  add_scene_arguments(lattice_cmd, lattice.scene);
  lattice_cmd->add_option("--out", lattice.out_dir, "Output directory (default out/<scene name>)");
  add_ensemble_options(lattice_cmd, lattice.members, lattice.threads);
  lattice_cmd->add_option("--seed", lattice.seed, "Random seed (overrides lattice.seed)")->check(kSeedRange);
  lattice_cmd->add_flag("!--no-plot", lattice.plot, "Do not write DIR/snapshot.png and DIR/profiles.png");
  lattice_cmd
      ->add_option("--checkpoint-every", lattice.checkpoint_every,
                   "Write DIR/checkpoint/ after every N finished members (SIGINT/SIGTERM always write one)")
      ->check(CLI::NonNegativeNumber);
  lattice_cmd
      ->add_flag("--resume", lattice.resume, "Continue from DIR/checkpoint/ (used by `silofill resume`)")
      ->group("");  // hidden
  for (int i = 1; i < argc; ++i)
    if (std::string_view(argv[i]) != "--resume") lattice.args.emplace_back(argv[i]);

  std::filesystem::path resume_dir;
  auto* resume_cmd = app.add_subcommand(
      "resume",
      "Continue an interrupted `silofill lattice` or `silofill continuum` run from DIR/checkpoint/ "
      "(byte-identical outputs)");
  resume_cmd->add_option("dir", resume_dir, "Output directory of the interrupted run")
      ->required()
      ->check(CLI::ExistingDirectory);

  CalibrateOptions calibrate;
  calibrate.command_line = command_line;
  auto* calibrate_cmd = app.add_subcommand(
      "calibrate", "Sweep the friction mu of a one-species scene and measure the angle of repose");
  add_scene_arguments(calibrate_cmd, calibrate.scene);
  calibrate_cmd->add_option("--mu", calibrate.mu, "Comma-separated friction values (default 0.05..0.5)")
      ->delimiter(',');
  calibrate_cmd
      ->add_option("--sizes", calibrate.sizes,
                   "Comma-separated silo widths L to measure the curve at, particles scaled with L^2 "
                   "(default: the scene's L); reports the spread of theta over the sizes")
      ->delimiter(',');
  calibrate_cmd->add_option(
      "--angle", calibrate.angle_deg,
      "Solve the measured curve for the mu that gives this angle (degrees), with its error");
  calibrate_cmd->add_option(
      "--psi", calibrate.psi,
      "With --mu-up: solve for the mu_dn whose angle is psi (radians) below theta(mu_up)");
  calibrate_cmd->add_option("--mu-up", calibrate.mu_up, "The sticky species' friction, for --psi");
  add_ensemble_options(calibrate_cmd, calibrate.members, calibrate.threads);
  calibrate_cmd->add_option("--out", calibrate.out_dir, "Output directory (default out/calibration)");

  ContinuumOptions continuum;
  continuum.command_line = command_line;
  auto* continuum_cmd = app.add_subcommand(
      "continuum", "Integrate the surface-flow equations of a scene to the steady state (SUNDIALS)");
  add_scene_arguments(continuum_cmd, continuum.scene);
  continuum_cmd->add_option("--out", continuum.out_dir, "Output directory (default out/<scene name>)");
  continuum_cmd->add_flag("!--no-plot", continuum.plot, "Do not write DIR/profiles.png");
  continuum_cmd
      ->add_option(
          "--checkpoint-every", continuum.checkpoint_every,
          "Restart the integrator and write DIR/checkpoint/ every N samples (resumable; transient only)")
      ->check(CLI::NonNegativeNumber);
  continuum_cmd
      ->add_flag("--resume", continuum.resume, "Continue from DIR/checkpoint/ (used by `silofill resume`)")
      ->group("");  // hidden
  continuum.args = lattice.args;
  run.args = lattice.args;
  reproduce.args = lattice.args;

  auto* bench_cmd = app.add_subcommand("bench", "What accuracy costs in time");
  bench_cmd->require_subcommand(1);
  ContinuumBenchOptions continuum_bench;
  continuum_bench.command_line = command_line;
  auto* bench_continuum_cmd =
      bench_cmd->add_subcommand("continuum", "Work-precision study of the continuum integrators (CSV + PNG)");
  add_scene_arguments(bench_continuum_cmd, continuum_bench.scene);
  bench_continuum_cmd->add_option("--out", continuum_bench.out_dir,
                                  "Output directory (default out/bench-continuum)");
  bench_continuum_cmd->add_option("--repeats", continuum_bench.repeats, "Runs per point (median wall time)")
      ->check(CLI::Range(1, 100));
  bench_continuum_cmd->add_flag("--quick", continuum_bench.quick, "A reduced grid (for tests)");
  bench_continuum_cmd
      ->add_option("--budget", continuum_bench.budget_seconds,
                   "Seconds per point: a series stops growing N after the first point slower than this")
      ->check(CLI::PositiveNumber);
  LatticeBenchOptions lattice_bench;
  lattice_bench.run.command_line = command_line;
  auto* bench_lattice_cmd = bench_cmd->add_subcommand(
      "lattice", "Error against time of the lattice estimates: ensemble size, run length, systematic shifts");
  bench_lattice_cmd
      ->add_option("scene", lattice_bench.run.scene.file,
                   "Scene file (default: the run default, mixture-small)")
      ->check(CLI::ExistingFile);
  bench_lattice_cmd->add_option("--set", lattice_bench.run.scene.overrides,
                                "Override a scene key (repeatable)");
  bench_lattice_cmd->add_option("--out", lattice_bench.run.out_dir,
                                "Output directory (default out/bench-lattice)");
  bench_lattice_cmd
      ->add_option("--threads", lattice_bench.run.threads, "Worker threads (the times are for this many)")
      ->check(CLI::Range(1, 4096));
  bench_lattice_cmd->add_option("--bootstrap", lattice_bench.run.bootstrap,
                                "Bootstrap resamples, as for run (default 200)");
  bench_lattice_cmd->add_option("--seed", lattice_bench.run.seed, "Random seed (overrides lattice.seed)")
      ->check(kSeedRange);
  bench_lattice_cmd->add_option("--max-members", lattice_bench.max_members,
                                "The ensemble-size series: 4, 8, ... this many members (default 64)");
  bench_lattice_cmd->add_option("--length-members", lattice_bench.length_members,
                                "Members per run length: 1/2, 1, 2, 4 x lattice.particles (default 8)");
  bench_lattice_cmd->add_option("--systematic-members", lattice_bench.systematic_members,
                                "Members per systematic variant (default 16)");
  bench_lattice_cmd
      ->add_option(
          "--systematic", lattice_bench.systematics,
          "A systematic variant NAME:table.key=value[,...] (repeatable; default: finite L, transient, "
          "rule variant)")
      ->type_name("NAME:KEY=VALUE,...");
  bench_lattice_cmd->add_flag("--quick", lattice_bench.quick,
                              "Run lengths 1, 2 x, and 16 / 4 / 4 members where the counts are not given "
                              "(for tests)");

  SweepOptions sweep;
  sweep.command_line = command_line;
  auto* sweep_cmd = app.add_subcommand(
      "sweep", "Run a grid of scenes (SWEEP.toml) into DIR/pNNNN/, restartable, serially or over MPI ranks");
  sweep_cmd->add_option("sweep", sweep.file, "Sweep file (TOML: [sweep] and [[axis]] tables; data/sweeps/)")
      ->required()
      ->check(CLI::ExistingFile);
  sweep_cmd->add_option("--out", sweep.out_dir, "Output directory")->required();
  sweep_cmd->add_option("--threads", sweep.threads, "Worker threads per process")->check(CLI::Range(1, 4096));
  sweep_cmd->add_flag("--point-plots", sweep.point_plots, "Write every point's figures too");

  auto* version_cmd = app.add_subcommand("version", "Print the version, git commit and library versions");
  auto* schema_cmd = app.add_subcommand("scene-doc", "Print the scene-format reference (docs/scenes.md)");

  // Every command with --out: --replace clears a DIR that holds another command's outputs
  // (output_directory.hpp).
  bool replace_outputs = false;
  std::vector<CLI::App*> with_out;
  for (CLI::App* sub : app.get_subcommands({})) {
    with_out.push_back(sub);
    for (CLI::App* nested : sub->get_subcommands({})) with_out.push_back(nested);
  }
  for (CLI::App* sub : with_out)
    if (sub->get_option_no_throw("--out"))
      sub->add_flag("--replace", replace_outputs,
                    "Remove the outputs of another command from DIR first, instead of refusing it");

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

  set_replace_outputs(replace_outputs);

  // Across MPI processes only the commands that share one ensemble's members run (processes.hpp); any
  // other would run whole on every rank, each writing the same files.
  if (const Processes procs = processes();
      procs.size > 1 &&
      !((run_cmd->parsed() && run.targets.empty()) || lattice_cmd->parsed() || sweep_cmd->parsed())) {
    if (procs.root())
      fmt::print(std::cerr,
                 "silofill: across {} MPI processes only `silofill run` (without --target) and `silofill "
                 "lattice` share their ensemble, and `silofill sweep` its points; run this command with one "
                 "process\n",
                 procs.size);
    return kExitBadInput;
  }
  if (check_cmd->parsed()) return check_command(check, std::cout, std::cerr);
  if (sweep_cmd->parsed()) return sweep_command(sweep, std::cout, std::cerr);
  if (theory_cmd->parsed()) return theory_command(theory, std::cout, std::cerr);
  if (run_cmd->parsed()) return run_pipeline_command(run, std::cout, std::cerr);
  if (reproduce_cmd->parsed()) return reproduce_command(reproduce, std::cout, std::cerr);
  if (plan_cmd->parsed()) return plan_command(plan, std::cout, std::cerr);
  if (rt_cmd->parsed()) {
    rt.form = *continuum::rt_form_from_string(form_name);
    return rt_command(rt, std::cout, std::cerr);
  }
  if (lattice_cmd->parsed()) return lattice_command(lattice, std::cout, std::cerr);
  if (resume_cmd->parsed()) {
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
  if (calibrate_cmd->parsed()) return calibrate_command(calibrate, std::cout, std::cerr);
  if (continuum_cmd->parsed()) return continuum_command(continuum, std::cout, std::cerr);
  if (bench_continuum_cmd->parsed()) return continuum_bench_command(continuum_bench, std::cout, std::cerr);
  if (bench_lattice_cmd->parsed()) return lattice_bench_command(lattice_bench, std::cout, std::cerr);
  if (version_cmd->parsed()) return version_command(std::cout);
  if (schema_cmd->parsed()) {
    std::cout << scene_reference_markdown();
    return kExitOk;
  }
  return kExitBadInput;
}

}  // namespace silofill::app
