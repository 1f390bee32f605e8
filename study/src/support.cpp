#include "silofill/study/support.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <fstream>
#include <sstream>

#include "silofill/compare/bounded_read.hpp"

namespace silofill::study {

using scene::Diagnostic;
using scene::load_default_scene;
using scene::load_scene_file;
using scene::LoadResult;
using scene::resolved_parameters;
using scene::Scene;

std::optional<Scene> load_selected_scene(const SceneSelection& selection, std::ostream& err) {
  const LoadResult result = selection.file ? load_scene_file(*selection.file, selection.overrides)
                                           : load_default_scene(selection.overrides);
  for (const Diagnostic& d : result.problems) fmt::print(err, "{}\n", d.format());
  return result.scene;
}

nlohmann::ordered_json resolved_parameters_json(const Scene& scene) {
  nlohmann::ordered_json parameters = nlohmann::ordered_json::object();
  for (const auto& [key, value] : resolved_parameters(scene)) parameters[key] = value;
  return parameters;
}

std::optional<nlohmann::ordered_json> read_json_file(const std::filesystem::path& path) {
  try {
    return nlohmann::ordered_json::parse(
        compare::read_file_bounded(path, compare::kMaxTableInputBytes, "silofill JSON output"));
  } catch (const compare::InputError&) {
    return std::nullopt;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

}  // namespace silofill::study
