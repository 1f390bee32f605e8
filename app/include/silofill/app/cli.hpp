// The `silofill` command line (CLI11): parses argv into the option structs of commands.hpp and runs one.
#pragma once

namespace silofill::app {

int run_cli(int argc, const char* const* argv);

}  // namespace silofill::app
