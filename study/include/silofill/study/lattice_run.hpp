// `silofill lattice` (fill a silo with the GMLG and measure its profiles), `silofill calibrate` (the
// angle of repose against friction) and `silofill bench lattice`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "silofill/study/exit_codes.hpp"
#include "silofill/study/scene_selection.hpp"

namespace silofill::study {

struct LatticeOptions {
  SceneSelection scene;
  std::optional<std::filesystem::path> out_dir;  // default out/<scene name>
  std::optional<int> members;                    // overrides lattice.members
  std::optional<int> threads;                    // default: hardware concurrency
  std::optional<std::uint64_t> seed;             // overrides lattice.seed
  bool plot = true;
  int checkpoint_every = 0;  // write DIR/checkpoint/ after every this many members (0: only when stopped)
  bool resume = false;       // continue from DIR/checkpoint/members.bin (set by `silofill resume`)
  std::vector<std::string> args;  // the command's arguments after `silofill`, for DIR/checkpoint/resume.json
  std::string command_line;
};
int lattice_command(const LatticeOptions& options, std::ostream& out, std::ostream& err);

struct CalibrateOptions {
  SceneSelection scene;    // the base scene whose lattice.mu is swept (default: built-in default scene)
  std::vector<double> mu;  // default 0.05, 0.10, ..., 0.50
  std::vector<int> sizes;  // silo widths L to measure the curve at (default: the scene's)
  std::optional<double> angle_deg;  // solve the curve for the mu that gives this angle
  std::optional<double> psi;        // with mu_up: solve for the mu_dn with theta(mu_up) - theta(mu_dn) = psi
  std::optional<double> mu_up;
  std::optional<int> members;
  std::optional<int> threads;
  std::optional<std::filesystem::path> out_dir;  // default out/calibration
  std::string command_line;
};
int calibrate_command(const CalibrateOptions& options, std::ostream& out, std::ostream& err);

}  // namespace silofill::study
