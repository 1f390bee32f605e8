// `silofill check FILE...`: validate scene files (and --set overrides); one line per problem on stderr.
// A scene meant for the lattice (a [lattice] table, or --for lattice) is checked with the lattice's own
// validation too, so that check says ok only for what `silofill lattice` then runs (issue 17 item 12).
#include <fmt/format.h>
#include <fmt/ostream.h>

#include "silofill/app/commands.hpp"
#include "silofill/scene/lattice_checks.hpp"
#include "silofill/scene/scene.hpp"

namespace silofill::app {

using scene::Diagnostic;
using scene::lattice_problems;
using scene::load_scene_file;
using scene::LoadResult;
using scene::resolved_parameters;

int check_command(const CheckOptions& options, std::ostream& out, std::ostream& err) {
  int status = kExitOk;
  for (const auto& file : options.files) {
    LoadResult result = load_scene_file(file, options.overrides);
    const bool for_lattice =
        result.scene && (options.purpose == "lattice" ||
                         (options.purpose == "auto" && result.scene->tables_given.count("lattice")));
    if (for_lattice)
      for (Diagnostic& d : lattice_problems(*result.scene)) result.problems.push_back(std::move(d));
    for (const Diagnostic& d : result.problems) fmt::print(err, "{}\n", d.format());
    if (!result.problems.empty()) {
      status = kExitBadInput;
      continue;
    }
    fmt::print(
        out, "{}: ok ({}, {} parameters resolved; {})\n", file.string(),
        result.scene->is_mixture() ? "mixture" : "one species", resolved_parameters(*result.scene).size(),
        for_lattice ? "runs on the lattice" : "theory only: not checked for the lattice (--for lattice)");
  }
  return status;
}

}  // namespace silofill::app
