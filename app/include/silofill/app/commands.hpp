// The subcommands of `silofill`, callable in-process (the CLI in cli.cpp only parses into these structs).
// Exit codes: 0 success, 1 a failure while running (solver, output), 2 invalid input (scene, options).
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "silofill/continuum/theory_params.hpp"
#include "silofill/study/exit_codes.hpp"
#include "silofill/study/scene_selection.hpp"

namespace silofill::app {

using study::kExitBadInput;
using study::kExitFailure;
using study::kExitOk;
using study::SceneSelection;

struct CheckOptions {
  std::vector<std::filesystem::path> files;
  std::vector<std::string> overrides;
  // "auto": also what the lattice needs (silofill/scene/lattice_checks.hpp) when the scene has a [lattice]
  // table; "lattice": always; "theory": the schema alone.
  std::string purpose = "auto";
};
int check_command(const CheckOptions& options, std::ostream& out, std::ostream& err);

struct TheoryOptions {
  SceneSelection scene;
  std::optional<std::filesystem::path> out_dir;  // default out/<scene name>
  bool plot = true;
  std::string command_line;  // recorded in the outputs
};
int theory_command(const TheoryOptions& options, std::ostream& out, std::ostream& err);

struct RtOptions {
  double Q = 0, L = 0, v0 = 0, lambda = 0, gamma = 0;
  continuum::RtForm form = continuum::RtForm::paper;
  std::optional<std::string> x;         // --x, comma-separated
  std::optional<std::string> range;     // --range a:b:n (linear)
  std::optional<std::string> logrange;  // --logrange a:b:n (geometric)
  bool comments = true;                 // "# " lines with the parameters before the header
  std::string command_line;             // recorded in the comments
};
int rt_command(const RtOptions& options, std::ostream& out, std::ostream& err);

int version_command(std::ostream& out);

// The shipped scenes and sweeps with their descriptions (exit 1 when the program finds no shipped data).
int scenes_command(std::ostream& out, std::ostream& err);

}  // namespace silofill::app
