// The r(x) constancy of a mixture run (compare/exponent_constancy.hpp) in summary.json and report.md:
// the segment exponents with their errors (the bootstrap's over members where it ran, else the fits'),
// the chi2 test of a constant r and the relative spread that the sweep's validity map shows.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "silofill/compare/study.hpp"

namespace silofill::study {

// {"window": [x_lo, x_hi], "segments": [{"x_lo", "x_hi", "x_mid", "points", "r", "r_err"}...], "mean",
//  "mean_err", "chi2", "dof", "p_value", "spread", "relative_spread", "relative_spread_err", "errors"};
// NaN as null.
nlohmann::ordered_json constancy_json(const compare::MixtureStudy& m);

// The report's paragraph.
std::string constancy_text(const compare::MixtureStudy& m);

}  // namespace silofill::study
