// Internal: the paper's values that a run's headline numbers are set beside
// (data/reference/paper-values.toml, compiled in), and the deviation of ours from each.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "silofill/compare/nonlinear_fit.hpp"
#include "silofill/scene/scene.hpp"

namespace silofill::study {

struct Reference {
  std::string name;  // "r", "v0", ...
  double value = std::numeric_limits<double>::quiet_NaN();
  double error = std::numeric_limits<double>::quiet_NaN();  // NaN: the paper gives none
  std::string source;
};

// The references for this scene: v0 and a always; r for a mixture (mixture A or B by its psi); lambda and
// the angle of repose of its mu for one species. Throws what toml++ throws on a broken reference file.
std::vector<Reference> paper_references(const scene::Scene& scene);

// (ours - paper)/sqrt(sigma^2 + sigma_paper^2); NaN where neither side has an error.
double deviation_sigmas(compare::Measurement ours, const Reference& ref);

}  // namespace silofill::study
