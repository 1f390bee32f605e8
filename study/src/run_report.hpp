// Internal: DIR/report.md of `silofill run` (docs/compare.md): the fitted values against the paper, the
// windows, the mixture's exponent and its constancy, model selection, the continuum overlay and what its
// accuracy costs, the notes, the figures and every resolved parameter.
#pragma once

#include <string>

#include "run_record.hpp"

namespace silofill::study {

std::string run_report(const RunRecord& run);

}  // namespace silofill::study
