#include "silofill/app/output_header.hpp"

#include <fmt/format.h>

#include "silofill/app/build_info.hpp"

namespace silofill::app {

std::vector<std::string> provenance_lines(std::string_view command_line) {
  return {fmt::format("silofill {} (git {})", version(), git_describe()),
          fmt::format("command: {}", command_line)};
}

std::vector<std::string> scene_header_lines(const Scene& scene, std::string_view command_line) {
  std::vector<std::string> lines = provenance_lines(command_line);
  lines.push_back(fmt::format("scene: {} ({})", scene.name, scene.source));
  lines.push_back("parameters (lattice units; angles in radians):");
  for (const auto& [key, value] : resolved_parameters(scene))
    lines.push_back(fmt::format("  {} = {}", key, value));
  return lines;
}

}  // namespace silofill::app
