// Internal: the joint fit of `silofill run` in report.md and summary.json (issue 34): each velocity form
// with its parameters, errors and chi^2 parts, the AIC table, the best form's correlation matrix, where the
// fitted continuum lies off the lattice (3 sigma and 5 %) on the outer region [0.5 L, 0.9 L), the mass
// balance and the theory's consistency table.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "silofill/compare/study.hpp"
#include "silofill/lattice/ensemble.hpp"

namespace silofill::study {

std::string joint_fit_section(const compare::Study& st, const lattice::EnsembleProfiles& e);
nlohmann::ordered_json joint_fit_json(const compare::Study& st);

}  // namespace silofill::study
