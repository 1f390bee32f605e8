#include "reanalysis_record.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/bounded_read.hpp"

namespace silofill::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

constexpr const char* kFormat = "silofill reanalysis 1";

[[noreturn]] void fail(const fs::path& file, const std::string& what, const std::string& expected) {
  throw ReanalysisRecordError(fmt::format("{}: {} (expected {})", file.string(), what, expected));
}

// j[key], checked for its type.
const json& member_of(const fs::path& file, const json& j, const char* key, json::value_t type,
                      const char* expected) {
  if (!j.contains(key)) fail(file, fmt::format("no key '{}'", key), expected);
  const json& v = j[key];
  const bool ok = type == json::value_t::number_unsigned ? v.is_number_unsigned() : v.type() == type;
  if (!ok) fail(file, fmt::format("'{}' is {}", key, v.dump()), expected);
  return v;
}

json parsed(const fs::path& file) {
  if (!fs::exists(file))
    fail(file, "no such file", "the reanalysis.json `silofill run` writes beside summary.json");
  std::string text;
  try {
    text = compare::read_file_bounded(file, compare::kMaxTextInputBytes, "reanalysis record");
  } catch (const compare::InputError& e) {
    fail(file, e.reason(), "a readable JSON file");
  }
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) fail(file, "not a JSON object", "a JSON object");
  if (j.value("format", "") != kFormat) fail(file, "no 'format' of this version", fmt::format("\"{}\"", kFormat));
  return j;
}

}  // namespace

void write_reanalysis_record(const fs::path& dir, const ReanalysisRecord& r) {
  ordered_json j;
  j["format"] = kFormat;
  j["scene"] = {{"source", r.source},
                {"overrides", r.overrides},
                {"members", r.members},
                {"seed", r.seed},
                {"text", r.scene_text}};
  j["bootstrap"] = r.bootstrap;
  j["binding"] = r.binding;
  j["member_tables"] = {"members.csv", "members-summary.csv"};
  compare::write_file_atomically(dir / kReanalysisFile, j.dump(2) + "\n");
}

ReanalysisRecord read_reanalysis_record(const fs::path& dir) {
  const fs::path file = dir / kReanalysisFile;
  const json j = parsed(file);
  using T = json::value_t;
  const json& scene = member_of(file, j, "scene", T::object, "a 'scene' object");
  ReanalysisRecord r;
  r.source = member_of(file, scene, "source", T::string, "scene.source, a string").get<std::string>();
  r.scene_text = member_of(file, scene, "text", T::string, "scene.text, a string").get<std::string>();
  for (const json& o : member_of(file, scene, "overrides", T::array, "scene.overrides, an array of strings")) {
    if (!o.is_string()) fail(file, fmt::format("scene.overrides holds {}", o.dump()), "strings");
    r.overrides.push_back(o.get<std::string>());
  }
  const auto members =
      member_of(file, scene, "members", T::number_unsigned, "scene.members, a positive integer").get<std::uint64_t>();
  if (members < 1 || members > 1000000) fail(file, fmt::format("scene.members {}", members), "1 to 1000000");
  r.members = static_cast<int>(members);
  r.seed = member_of(file, scene, "seed", T::number_unsigned, "scene.seed, an unsigned integer").get<std::uint64_t>();
  const auto bootstrap =
      member_of(file, j, "bootstrap", T::number_unsigned, "bootstrap, an unsigned integer").get<std::uint64_t>();
  if (bootstrap > 1000000) fail(file, fmt::format("bootstrap {}", bootstrap), "0 to 1000000");
  r.bootstrap = static_cast<int>(bootstrap);
  r.binding = member_of(file, j, "binding", T::string, "binding, a string").get<std::string>();
  return r;
}

}  // namespace silofill::study
