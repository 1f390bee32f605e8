// Internal: the analysis's wall times for timing.json (`silofill run` and `silofill compare`): the joint fit
// (in all and per form, with its model solves) and the continuum's levels of the accuracy study. Kept out of
// summary.json, which is byte-identical between identical runs.
#pragma once

#include <nlohmann/json.hpp>

#include "silofill/compare/study.hpp"

namespace silofill::study {

// Adds continuum_seconds, joint_fit_seconds, joint_fit_forms and continuum_cost (where there are any) to t.
void add_analysis_timing(nlohmann::ordered_json& t, const compare::Study& st);

}  // namespace silofill::study
