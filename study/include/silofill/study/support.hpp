// Internal: what every scene-running subcommand does the same way.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <ostream>

#include "silofill/scene/scene.hpp"
#include "silofill/study/exit_codes.hpp"
#include "silofill/study/scene_selection.hpp"

namespace silofill::study {

// Loads the selected scene (or the built-in default) with its overrides; prints each problem to err.
std::optional<scene::Scene> load_selected_scene(const SceneSelection& selection, std::ostream& err);

// Every resolved parameter as a JSON object (key -> value text), in schema order.
nlohmann::ordered_json resolved_parameters_json(const scene::Scene& scene);

// A JSON file silofill wrote (summary.json, plan.json, status.json, ...); empty when it is missing or does
// not parse.
std::optional<nlohmann::ordered_json> read_json_file(const std::filesystem::path& path);

// Degrees, for reports only.
inline double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

}  // namespace silofill::study
