// A scene: one TOML file (data/scenes/*.toml) that fixes every parameter of a run.
// Loading validates the file against the schema (scene/src/schema.cpp) and reports each problem as
// `FILE:LINE:COL: key: what is wrong (expected ...)`. Command-line `--set key=value` overrides pass through
// the same validation. docs/scenes.md is generated from the same schema.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "silofill/continuum/pde/pde_params.hpp"
#include "silofill/continuum/theory_params.hpp"
#include "silofill/lattice/lattice_params.hpp"

namespace silofill::scene {

struct Scene {
  std::string name;
  std::string description;
  std::string source;  // the file it was read from, or "<built-in default>"
  continuum::TheoryParams theory;
  lattice::LatticeParams lattice;
  continuum::pde::PdeParams pde;  // [continuum]: the time-dependent integration
  // lattice.rules: the rule set whose defaults the [lattice] keys not given take ("runners" or
  // "old-model", docs/calibration.md "The defaults").
  std::string lattice_rules = "runners";

  // Where each key the user gave was written (dotted key, e.g. "silo.Q" -> position), and the tables the
  // file or the overrides hold: what later checks (the lattice's, lattice_checks.hpp) report against.
  struct Position {
    std::string file;  // the scene file, or "--set"
    int line = 1, column = 1;
  };
  std::map<std::string, Position> given_at;
  std::set<std::string> tables_given;

  bool is_mixture() const { return theory.mixture.has_value(); }
};

// One problem found in a scene file or in a --set override.
struct Diagnostic {
  std::string file;  // scene file path, or "--set" for a command-line override
  int line = 1;      // 1-based; for an override, the 1-based index of the --set option
  int column = 1;    // 1-based
  std::string key;   // dotted key, e.g. "silo.L"; empty for a syntax error
  std::string message;
  std::string expected;

  // FILE:LINE:COL: key: message (expected ...)
  std::string format() const;
};

struct LoadResult {
  std::optional<Scene> scene;        // set exactly when problems is empty
  std::vector<Diagnostic> problems;  // in file order, one per problem
};

// Overrides are "dotted.key=value"; the value is read as a TOML value, or as a string if it is not one.
LoadResult load_scene_file(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
LoadResult load_scene_text(std::string_view text, std::string_view source_name,
                           const std::vector<std::string>& overrides = {});

// The built-in default scene: the same text as data/scenes/default.toml, compiled in.
std::string_view default_scene_text();
LoadResult load_default_scene(const std::vector<std::string>& overrides = {});

// Every resolved parameter (defaults filled in) as dotted key and value, doubles in 17 significant digits;
// angles in radians. Written into the header of every output.
std::vector<std::pair<std::string, std::string>> resolved_parameters(const Scene& scene);

// The scene-format reference (docs/scenes.md), generated from the schema.
std::string scene_reference_markdown();

}  // namespace silofill::scene
