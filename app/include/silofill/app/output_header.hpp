// The provenance lines at the top of every output: program, version, git commit, command, scene source
// and every resolved parameter.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "silofill/app/scene.hpp"

namespace silofill::app {

std::vector<std::string> provenance_lines(std::string_view command_line);
std::vector<std::string> scene_header_lines(const Scene& scene, std::string_view command_line);

}  // namespace silofill::app
