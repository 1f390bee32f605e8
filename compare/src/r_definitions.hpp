// What the lattice's R counts, held against the paper (issue 34 item 2): the rolling layer counted two ways,
// every non-bulk grain within flight_rows of the top (R, the comparison's) and the movers alone (R_moving),
// each with its speed profile v = J/R_def = v0 - a/x, horizontal and along the surface (J/(R_def cos theta)),
// and how proportional to x it is (R_def = b x + c on the profile window). The paper's numbers: v0 = 0.90 +-
// 0.01, a = 1.6 +- 0.2 and R proportional to x "with reasonable precision".
#pragma once

#include <string>
#include <vector>

#include "silofill/compare/study.hpp"

namespace silofill::compare {

// Empty when the ensemble has no R_moving (an old checkpoint); a definition whose fits fail has NaNs and
// a note.
std::vector<RDefinition> r_definitions(const lattice::EnsembleProfiles& e, double lo, double hi);

}  // namespace silofill::compare
