#include "shipped_data.hpp"

#include "silofill/scene/shipped.hpp"

#ifndef SILOFILL_DATA_FROM_BIN
#error "SILOFILL_DATA_FROM_BIN (the data directory relative to the installed program's) is set by CMake"
#endif

namespace silofill::app {
namespace fs = std::filesystem;

namespace {

// Installed (BINDIR/../share/silofill) first, then the build tree's share/silofill beside the program.
DataDirectory find_data_directory() {
  DataDirectory found;
  std::error_code ec;
  const fs::path program = fs::canonical("/proc/self/exe", ec);
  if (ec) return found;
  const fs::path bin = program.parent_path();
  found.looked_in = {(bin / SILOFILL_DATA_FROM_BIN).lexically_normal(), bin / "share" / "silofill"};
  for (const fs::path& candidate : found.looked_in) {
    std::error_code dir_ec;
    if (fs::is_directory(candidate, dir_ec)) {
      found.dir = candidate;
      break;
    }
  }
  return found;
}

}  // namespace

const DataDirectory& data_directory() {
  static const DataDirectory found = find_data_directory();
  return found;
}

std::optional<fs::path> shipped_dir(std::string_view subdir) {
  if (!data_directory().dir) return std::nullopt;
  return *data_directory().dir / subdir;
}

CLI::Validator shipped_file(std::string_view subdir, std::string_view kind) {
  return CLI::Validator(
      [subdir = std::string(subdir), kind = std::string(kind)](std::string& text) -> std::string {
        auto found = scene::find_shipped(text, shipped_dir(subdir), kind);
        if (auto* error = std::get_if<std::string>(&found)) return *error;
        text = std::get<fs::path>(found).string();
        return {};
      },
      "FILE or NAME");
}

CLI::Validator shipped_file_if_named(std::string_view subdir) {
  return CLI::Validator(
      [subdir = std::string(subdir)](std::string& text) -> std::string {
        auto found = scene::find_shipped(text, shipped_dir(subdir), "scene");
        if (auto* path = std::get_if<fs::path>(&found)) text = path->string();
        return {};
      },
      "FILE or NAME");
}

}  // namespace silofill::app
