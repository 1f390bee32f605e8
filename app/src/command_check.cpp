// `silofill check FILE...`: validate scene files (and --set overrides); one line per problem on stderr.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include "silofill/app/commands.hpp"
#include "silofill/app/scene.hpp"

namespace silofill::app {

int check_command(const CheckOptions& options, std::ostream& out, std::ostream& err) {
  int status = kExitOk;
  for (const auto& file : options.files) {
    const LoadResult result = load_scene_file(file, options.overrides);
    for (const Diagnostic& d : result.problems) fmt::print(err, "{}\n", d.format());
    if (!result.problems.empty()) {
      status = kExitBadInput;
      continue;
    }
    fmt::print(out, "{}: ok ({}, {} parameters resolved)\n", file.string(),
               result.scene->is_mixture() ? "mixture" : "one species",
               resolved_parameters(*result.scene).size());
  }
  return status;
}

}  // namespace silofill::app
