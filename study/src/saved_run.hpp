// Internal: a finished `silofill run` read back from its DIR for `silofill compare` (compare_run.hpp): the
// scene rebuilt from reanalysis.json, its lattice parameters and the ensemble combined from the member
// tables, as the run had them.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>

#include "silofill/lattice/ensemble.hpp"
#include "silofill/lattice/lattice_params.hpp"
#include "silofill/scene/scene.hpp"

namespace silofill::study {

struct SavedRun {
  scene::Scene scene;
  lattice::LatticeParams params;
  lattice::EnsembleProfiles ensemble;
  int bootstrap = 0;  // the run's resamples
};

// Nothing, with what is wrong on err (the file, the line, what was expected), when DIR does not hold a
// usable run.
std::optional<SavedRun> load_saved_run(const std::filesystem::path& dir, std::ostream& err);

}  // namespace silofill::study
