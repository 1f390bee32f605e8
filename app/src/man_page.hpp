// The manual page silofill(1), written from the command line's own --help texts (issue 20): installed as
// share/man/man1/silofill.1.gz, and printed by `silofill man-page`.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <string_view>

namespace silofill::app {

// TEXT as roff that man prints as written: backslashes and minus signs escaped, and no line that starts
// with a control character ('.' or '\'').
std::string roff_escaped(std::string_view text);

// The page: NAME, SYNOPSIS, DESCRIPTION, one COMMANDS subsection per subcommand (nested ones too, e.g.
// "silofill bench lattice") holding its --help text, FILES, EXIT STATUS, SEE ALSO.
std::string man_page(CLI::App& app, std::string_view version);

}  // namespace silofill::app
