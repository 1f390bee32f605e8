// The shipped scenes and sweeps by name (issue 20): `silofill run mixture-B` runs DIR/mixture-B.toml, where
// DIR is the scenes directory of the data silofill ships (share/silofill/scenes under the install prefix, or
// in the build tree). A file path always wins over a name.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace silofill::scene {

// One shipped TOML file: its name (the file name without .toml) and the description it gives.
struct ShippedFile {
  std::string name;
  std::filesystem::path file;
  std::string description;  // TABLE.description, empty if it has none
  std::string problem;      // why the file could not be read or parsed, empty if it could
};

// The *.toml files of DIR, sorted by name, each with the string TABLE.description ("scene" for scenes,
// "sweep" for sweeps). A file that does not parse is listed with its problem; a missing DIR lists nothing.
std::vector<ShippedFile> shipped_files(const std::filesystem::path& dir, std::string_view table);

// What a command-line argument names: the file itself if it exists (a path wins), else the shipped file of
// that name in DIR ("mixture-B" or "mixture-B.toml", no directory part). Otherwise the error to print,
// which lists the names there are. KIND ("scene", "sweep") words the error.
std::variant<std::filesystem::path, std::string> find_shipped(std::string_view argument,
                                                              const std::optional<std::filesystem::path>& dir,
                                                              std::string_view kind);

}  // namespace silofill::scene
