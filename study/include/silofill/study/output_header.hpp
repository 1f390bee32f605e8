// The provenance lines at the top of every output: program, version, git commit, command, scene source
// and every resolved parameter.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "silofill/scene/scene.hpp"

namespace silofill::study {

std::vector<std::string> provenance_lines(std::string_view command_line);
std::vector<std::string> scene_header_lines(const scene::Scene& scene, std::string_view command_line);

// One argument as a POSIX shell word: as it is when it is plain, else in single quotes, and as $'...'
// with \n, \t, \xHH escapes when it holds a control character — so that the recorded command line stays
// one line and can be pasted back into a shell.
std::string shell_word(std::string_view argument);

// Scene text for a Markdown report: <, > and & as entities, so that a name or description is shown as
// text and never read as HTML.
std::string markdown_text(std::string_view text);

}  // namespace silofill::study
