// Internal: what `silofill plan` and `silofill bench lattice` share with `silofill run`.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "silofill/compare/nonlinear_fit.hpp"
#include "silofill/lattice/ensemble.hpp"
#include "silofill/scene/scene.hpp"
#include "silofill/study/run.hpp"
#include "target_ensemble.hpp"

namespace silofill::study {

// Shared with `silofill plan`: the scene of a run (file, compiled-in text or the built-in default, with
// --members and --seed; messages on err), its output directory, its --target list (a message on err for a
// bad one), and the standard errors the run would report for the targets on an ensemble (the comparison
// with `bootstrap` resamples, no continuum).
std::optional<scene::Scene> run_scene(const RunOptions& options, std::ostream& err);
std::filesystem::path run_dir(const RunOptions& options, const scene::Scene& scene);
std::optional<std::vector<Target>> run_targets(const std::vector<std::string>& texts, std::ostream& err);
std::vector<double> target_errors(const lattice::EnsembleProfiles& ensemble, const scene::Scene& scene,
                                  int bootstrap, const std::vector<Target>& targets);
// The same comparison's headline numbers by name (summary.json's names, e.g. "r", "theta_rep_deg", "v0"):
// value and reported error (bootstrap when there is one). NaN where the ensemble does not define one.
std::vector<compare::Measurement> headline_measurements(const lattice::EnsembleProfiles& ensemble,
                                                        const scene::Scene& scene, int bootstrap,
                                                        const std::vector<std::string>& names);

}  // namespace silofill::study
