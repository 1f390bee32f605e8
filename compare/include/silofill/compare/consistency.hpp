// The theory's own consistency on a lattice run (issue 34 item 4, physics.md §2.4): relations the continuum
// theory says must hold between numbers measured in different ways, each as a row with both estimates and
// the pull between them, pull = (first - second)/sqrt(sigma_1^2 + sigma_2^2). The two estimates come from
// the same ensemble, so they are correlated; the pull ignores that correlation and is a guide, not a test
// at a stated level. Verdicts: "holds" for |pull| < 2, "tension" for 2-3, "fails" for >= 3, "no estimate"
// where either side is missing.
#pragma once

#include <string>
#include <vector>

#include "silofill/compare/nonlinear_fit.hpp"

namespace silofill::compare {

struct ConsistencyRow {
  std::string relation;  // what the theory says, in words
  std::string first_name, second_name;
  Measurement first, second;
  double pull = 0;
  std::string verdict;
};

ConsistencyRow consistency_row(std::string relation, std::string first_name, Measurement first,
                               std::string second_name, Measurement second);

// A fixed-width text rendering (Markdown table rows, with the header).
std::string consistency_markdown(const std::vector<ConsistencyRow>& rows);

}  // namespace silofill::compare
