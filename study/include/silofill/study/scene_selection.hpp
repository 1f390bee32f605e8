// The scene a command runs: a file, or the built-in default, with the user's --set overrides.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace silofill::study {

struct SceneSelection {
  std::optional<std::filesystem::path> file;  // empty: the built-in default scene
  std::vector<std::string> overrides;         // --set key=value
};

}  // namespace silofill::study
