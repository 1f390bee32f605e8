// The shipped scenes and sweeps by name: the listing of `silofill scenes` and the lookup of a SCENE or
// SWEEP argument that is not a file.
#include "silofill/scene/shipped.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>

#include "silofill/compare/bounded_read.hpp"
#include "silofill/scene/overrides.hpp"

namespace silofill::scene {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kExtension = ".toml";

// TABLE.description of the file's text; the problem instead when the file is not one silofill can read.
void read_description(ShippedFile& entry, std::string_view table) {
  std::string text;
  try {
    text = compare::read_file_bounded(entry.file, compare::kMaxTextInputBytes, "TOML file");
  } catch (const compare::InputError& e) {
    entry.problem = e.reason();
    return;
  }
  if (find_excessive_nesting(text)) {
    entry.problem = fmt::format("keys nested more than {} levels deep", kMaxNesting);
    return;
  }
  try {
    const toml::table root = toml::parse(text, entry.file.string());
    entry.description = root[table]["description"].value_or(std::string());
  } catch (const toml::parse_error& e) {
    entry.problem = fmt::format("syntax error at line {}: {}", e.source().begin.line, e.description());
  }
}

// The regular *.toml files of DIR, by name; none when DIR is missing or unreadable.
std::vector<fs::path> toml_files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code type_ec;
    if (it->path().extension() == kExtension && fs::is_regular_file(it->path(), type_ec))
      files.push_back(it->path());
  }
  // By name: "mono" before "mono-small", which a sort of the file names ("mono-small.toml" < "mono.toml")
  // would put after it.
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.stem() < b.stem(); });
  return files;
}

// The file a name stands for in DIR: "mixture-B" and "mixture-B.toml" both name DIR/mixture-B.toml.
std::optional<fs::path> shipped_file_named(std::string_view name, const fs::path& dir) {
  if (name.empty()) return {};
  std::string file(name);
  if (!file.ends_with(kExtension)) file += kExtension;
  std::error_code ec;
  const fs::path path = dir / file;
  if (!fs::is_regular_file(path, ec)) return {};
  return path;
}

}  // namespace

std::vector<ShippedFile> shipped_files(const fs::path& dir, std::string_view table) {
  std::vector<ShippedFile> files;
  for (const fs::path& p : toml_files_in(dir)) {
    ShippedFile entry{p.stem().string(), p, {}, {}};
    read_description(entry, table);
    files.push_back(std::move(entry));
  }
  return files;
}

std::variant<fs::path, std::string> find_shipped(std::string_view argument,
                                                 const std::optional<fs::path>& dir, std::string_view kind) {
  const fs::path as_path(argument);
  std::error_code ec;
  if (fs::is_regular_file(as_path, ec)) return as_path;
  if (fs::is_directory(as_path, ec)) return fmt::format("{} is a directory, not a {} file", argument, kind);
  if (argument.find('/') != std::string_view::npos) return fmt::format("no file {}", argument);
  if (dir) {
    if (std::optional<fs::path> shipped = shipped_file_named(argument, *dir)) return *shipped;
  }
  const std::string what = fmt::format("'{}' is neither a file nor the name of a shipped {}", argument, kind);
  if (!dir) return what + " (no shipped data found beside the program)";
  std::string names;
  for (const fs::path& p : toml_files_in(*dir)) names += (names.empty() ? "" : ", ") + p.stem().string();
  if (names.empty()) return fmt::format("{} ({} holds none)", what, dir->string());
  return fmt::format("{}; the shipped {}s (in {}) are: {}", what, kind, dir->string(), names);
}

}  // namespace silofill::scene
