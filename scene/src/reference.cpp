// What the schema says, for people: the resolved parameter list of a scene (written into every output
// header) and the scene-format reference docs/scenes.md. Both walk the schema in its order.
#include <fmt/format.h>

#include "schema.hpp"
#include "silofill/scene/scene.hpp"

namespace silofill::scene {
namespace {

using schema::KeySpec;
using schema::Need;
using schema::TableSpec;
using schema::Type;

struct ShippedScene {
  std::string_view file;
  std::string_view description;  // must equal the file's scene.description; a test compares them
};

// The scene files under data/scenes; a test checks this list against the directory.
constexpr ShippedScene kShipped[] = {
    {"continuum-closureA.toml",
     "Mixture, closure A, psi = 0.15 rad, r = gamma psi L/Q = 0.3: the PDE to the steady state"},
    {"continuum-matrix.toml",
     "Mixture through the collision matrix (preset = closure A), active layer and stratigraphy"},
    {"continuum-mono.toml",
     "Monodisperse silo, thin flow, constant v: the PDE from an empty silo to the steady state"},
    {"default.toml",
     "Monodisperse silo, mu = 0.25 (theta_rep = 57 deg), velocity correction lambda = 0.1 (paper Fig. 3)"},
    {"erosion-study.toml",
     "Rule study (not calibrated): family B with erosion, L = 100, mu = 0.25, 250000 particles x 4 members"},
    {"mixture-A.toml",
     "Lattice mixture A: mu_up = 0.25, mu_dn = 0.152 (psi = 0.144 rad), Q_up = Q_dn = 0.15, 240000 particles "
     "x 20 members"},
    {"mixture-B.toml",
     "Lattice mixture B: mu_up = 0.25, mu_dn = 0.0661 (psi = 0.500 rad), Q_up = Q_dn = 0.15, 240000 "
     "particles "
     "x 20 members"},
    {"mixture-small.toml",
     "Lattice mixture, small: L = 60, mu_up = 0.25, mu_dn = 0.0685, Q_up = Q_dn = 0.15, 24000 particles x 8 "
     "members"},
    {"mono-small.toml", "One species, small: L = 60, Q = 0.3, mu = 0.25, 24000 particles x 4 members"},
    {"mono.toml",
     "One species at the paper's scale: L = 200, Q = 0.3, mu = 0.25, 240000 particles x 20 members"},
    {"paper-mixture-A.toml",
     "Mixture A: theta_up = 57 deg, psi = 0.15 rad, r = 0.19 as measured in the paper"},
    {"paper-mixture-B.toml",
     "Mixture B: theta_up = 57 deg, psi = 0.5 rad, r = 0.51 as measured in the paper"},
    {"runners.toml",
     "Rule study (not calibrated): erosion with runners, L = 100, mu = 0.25, 250000 particles x 4 members"},
    {"thick-flow.toml",
     "Monodisperse silo in the thick-flow model, theta_n = theta_rep = 57 deg, lambda = 0"},
};

// The example of the error-message section; its diagnostics are produced by the real loader, so the
// documentation shows what silofill prints, not what someone remembered.
constexpr std::string_view kExampleName = "example.toml";
constexpr std::string_view kExampleText =
    "[silo]\n"
    "L = -1\n"
    "Q = 0.3\n"
    "\n"
    "[theory]\n"
    "gama = 1.0\n"
    "rt_form = \"minus \"\n";
const std::vector<std::string> kExampleOverrides = {"theory.v0=fast"};

std::string type_cell(const KeySpec& k) {
  switch (k.type) {
    case Type::floating:
      return "float";
    case Type::integer:
      return "integer";
    case Type::string:
    case Type::choice:
      return "string";
    case Type::angle:
      return "angle";
  }
  return "";
}

std::string key_cell(const KeySpec& k) {
  if (k.deg_name.empty()) return fmt::format("`{}`", k.name);
  return fmt::format("`{}` / `{}`", k.name, k.deg_name);
}

std::string unit_cell(const KeySpec& k) {
  if (k.type == Type::angle) return "rad (deg for `_deg`)";
  return std::string(k.unit);
}

std::string allowed_cell(const KeySpec& k) {
  std::string out;
  if (k.type == Type::choice) {
    for (auto c : k.choices) out += fmt::format("{}`\"{}\"`", out.empty() ? "" : ", ", c);
  } else if (k.type == Type::string) {
    out = "any string";
  } else {
    out = schema::range_text(k, false);
    if (k.type == Type::angle) out += fmt::format(" ({})", schema::range_text(k, true));
  }
  if (!k.cross_rule.empty()) out += fmt::format("; {}", k.cross_rule);
  return out;
}

std::string_view required_cell(const KeySpec& k) {
  switch (k.need) {
    case Need::optional:
      return "no";
    case Need::required:
      return "yes";
    case Need::required_without_mixture:
      return "unless [mixture]";
    case Need::required_for_thick_flow:
      return "when flow = \"thick\"";
  }
  return "";
}

std::string value_text(const schema::Value& v) {
  if (const auto* d = std::get_if<double>(&v)) return schema::format_double(*d);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  return fmt::format("\"{}\"", std::get<std::string>(v));
}

std::string default_cell(const KeySpec& k) {
  std::string out = k.default_doc.empty() ? "-" : std::string(k.default_doc);
  if (k.old_model) out += fmt::format(" (old-model: {})", value_text(*k.old_model));
  return out;
}

void append_tables(std::string& md) {
  md += "## Tables and keys\n\n";
  for (const TableSpec& t : schema::tables()) {
    md += fmt::format("### [{}]{}\n\n{}\n\n", t.name, t.optional_table ? " (optional)" : "", t.description);
    md += "| key | type | unit | default | allowed | required | description |\n";
    md += "|---|---|---|---|---|---|---|\n";
    for (const KeySpec& k : t.keys)
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", key_cell(k), type_cell(k), unit_cell(k),
                        default_cell(k), allowed_cell(k), required_cell(k), k.description);
    md += "\n";
  }
}

void append_example(std::string& md) {
  md +=
      fmt::format("For example, `silofill check {}` with `--set {}` on\n\n```toml\n{}```\n\nprints\n\n```\n",
                  kExampleName, kExampleOverrides.front(), kExampleText);
  for (const auto& d : load_scene_text(kExampleText, kExampleName, kExampleOverrides).problems)
    md += d.format() + "\n";
  md += "```\n\n";
}

}  // namespace

std::vector<std::pair<std::string, std::string>> resolved_parameters(const Scene& scene) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const TableSpec& t : schema::tables()) {
    if (t.optional_table && !scene.is_mixture()) continue;
    for (const KeySpec& k : t.keys) {
      out.emplace_back(k.dotted(), k.show(scene));
      // Where the parameters came from belongs with the scene's identity, before the physics.
      if (k.dotted() == "scene.description") out.emplace_back("scene.source", scene.source);
    }
  }
  return out;
}

std::string scene_reference_markdown() {
  std::string md;
  md += "# Scene files\n\n";
  md +=
      "<!-- Generated from the scene schema by scene_reference_markdown() (scene/src/reference.cpp).\n"
      "     Do not edit by hand: the test scene_files.DocsMatchGeneratedText fails when this file differs\n"
      "     from the generated text, and rewrites it when run with SILOFILL_UPDATE_DOCS=1. -->\n\n";
  md +=
      "A scene is one TOML file (`data/scenes/*.toml`) that fixes every parameter of a run. Keys left out\n"
      "take the defaults below; every resolved value is recorded in the header of each output.\n\n"
      "- Units are lattice units: lengths in lattice constants, times in update steps, fluxes in particles\n"
      "  per update step.\n"
      "- Angles are given in radians as `key` or in degrees as `key_deg` (`theta_rep_deg = 57`), never\n"
      "  both; internally they are radians.\n"
      "- Float keys accept integers (`L = 200`); `nan` and `inf` are rejected.\n"
      "- Any key can be overridden on the command line with `--set table.key=value`, e.g.\n"
      "  `--set silo.L=300 --set theory.rt_form=minus`. The value is read as a TOML value, or as a plain\n"
      "  string if it is not one (so `minus` needs no quotes, and a string that looks like a number needs\n"
      "  them: `--set 'scene.name=\"2024\"'`). Overrides pass exactly the checks of the file. An override\n"
      "  may add a key the file lacks (`--set theory.theta_n_deg=57`) or create the `[mixture]` table, and\n"
      "  it replaces the file's value in either unit (`--set theory.theta_rep=1.0` replaces\n"
      "  `theta_rep_deg`).\n\n";
  md +=
      "## Error messages\n\n"
      "All problems of a scene are reported at once, one line each, in file order:\n\n"
      "```\nFILE:LINE:COL: key: what is wrong (expected ...)\n```\n\n"
      "A problem in an override is reported with the file `--set`, the number of the `--set` option as\n"
      "the line (1 for the first), and as the column 1 for the key or the column where the value starts in\n"
      "`key=value`. A TOML syntax error stops the parser, so it is the only problem reported for its file.\n"
      "`silofill check` prints the diagnostics and exits with status 2 when there is any problem.\n\n";
  append_example(md);
  append_tables(md);
  md +=
      "## Rules between parameters\n\n"
      "- `theory.theta_n` is required when `flow = \"thick\"`.\n"
      "- `theory.lambda` must be 0 when `flow = \"thick\"`: the velocity correction is defined for thin "
      "flow\n"
      "  only.\n"
      "- `theory.x_min < silo.L`.\n"
      "- `mixture.theta_up > mixture.theta_dn`: \"up\" is the stickier species.\n"
      "- With a `[mixture]`, `silo.Q` may be left out and is then `Q_up + Q_dn`; if given, it must equal\n"
      "  `Q_up + Q_dn` to 1e-12 relative.\n"
      "- With `slope = \"tan\"` and thin flow, the closed-form angle at `x_min`, `theta_rep - v0/(gamma "
      "x_min)`\n"
      "  (`theta_rep - v0/(gamma x_min + lambda)` when `rt_form = \"conservative\"` and `lambda != 0`), "
      "must\n"
      "  be above -pi/2, i.e. `x_min > v0/(gamma (theta_rep + pi/2))`.\n\n"
      "These rules live in `continuum::check_theory_params`, so parameters set in code obey them too. A "
      "rule\n"
      "is checked only when every key it reads passed its own check, so that it never judges a default in\n"
      "place of a rejected value.\n\n";
  md +=
      "## Shipped scenes\n\n"
      "`data/scenes/default.toml` is also compiled into `silofill` as the built-in default scene.\n"
      "A shipped scene can be named instead of given by its path: `silofill run mixture-B` runs\n"
      "`mixture-B.toml` of the shipped data (`data/scenes/` in the build tree, "
      "`PREFIX/share/silofill/scenes/`\n"
      "installed). A file path wins over a name; `silofill scenes` lists the names.\n\n"
      "| file | description |\n|---|---|\n";
  for (const auto& s : kShipped) md += fmt::format("| `data/scenes/{}` | {} |\n", s.file, s.description);
  return md;
}

}  // namespace silofill::scene
