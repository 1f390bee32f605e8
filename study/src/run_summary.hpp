// Internal: DIR/summary.json of `silofill run` (docs/compare.md): provenance, the targets of a targeted
// run, the exponent r and its constancy, the angles, gamma, the lambda forms, v0 and a with their errors,
// model selection, each value beside the paper's, the mixture's checks, the continuum overlay, the notes,
// every resolved parameter and the files written. No times: those go to timing.json.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_record.hpp"

namespace silofill::study {

nlohmann::ordered_json run_summary_json(const RunRecord& run, const std::vector<std::string>& outputs);

}  // namespace silofill::study
