// Where this silofill's shipped data is (issue 20), and the command-line arguments that may name it.
//
// The data directory is share/silofill beside the program: BINDIR/../share/silofill under an install
// prefix (the relative path is the build's, SILOFILL_DATA_FROM_BIN), or share/silofill in the build tree,
// which CMake links to the source tree's data/. It holds scenes/, sweeps/ and reference/. Nothing else is
// searched: an installed silofill never reads the tree it was built from.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

namespace silofill::app {

struct DataDirectory {
  std::optional<std::filesystem::path> dir;      // the first candidate that exists
  std::vector<std::filesystem::path> looked_in;  // every candidate, in the order they were tried
};

// The data directory of the running program (found once, from /proc/self/exe).
const DataDirectory& data_directory();

// DIR/SUBDIR of the data directory ("scenes", "sweeps"), if there is a data directory.
std::optional<std::filesystem::path> shipped_dir(std::string_view subdir);

// A SCENE or SWEEP argument: an existing file is kept as given; a name ("mixture-B") becomes the shipped
// file's path; anything else fails validation with a message that lists the shipped names.
CLI::Validator shipped_file(std::string_view subdir, std::string_view kind);

// The same, for `silofill check FILE...`: a name becomes the shipped file's path, and anything else is kept
// as given, so that check reports it beside the other files' problems instead of refusing them all.
CLI::Validator shipped_file_if_named(std::string_view subdir);

}  // namespace silofill::app
