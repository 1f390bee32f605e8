// Internal: what a finished `silofill run` hands to the writers of its summary.json and report.md: the
// scene as run, the ensemble, the comparison and its headline numbers beside the paper's, the targets of
// a targeted run and the figures written. Views: the run owns each part.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "run_headlines.hpp"
#include "run_references.hpp"
#include "silofill/compare/study.hpp"
#include "silofill/lattice/ensemble.hpp"
#include "silofill/lattice/lattice_params.hpp"
#include "silofill/scene/scene.hpp"
#include "target_ensemble.hpp"

namespace silofill::study {

struct RunRecord {
  const scene::Scene& scene;  // with the members a targeted run ended at
  const lattice::LatticeParams& params;
  const lattice::EnsembleProfiles& ensemble;
  const compare::Study& study;
  const std::vector<Headline>& heads;
  const std::vector<Reference>& refs;
  const std::vector<Target>& targets;  // empty: a run of fixed members
  const TargetOutcome& targeted;       // its rounds (empty for a run of fixed members)
  const std::string& command_line;     // result_relevant_command_line
  const std::vector<std::filesystem::path>& figures;
};

}  // namespace silofill::study
