// The figure of a scene's closed-form theory: R(x) (and R_up, R_dn), theta(x) in degrees, h(x), and v(x)
// or the deposit composition Phi_up, Phi_dn for a mixture.
#pragma once

#include <string>

#include "silofill/compare/plot_profiles.hpp"
#include "silofill/continuum/theory_profiles.hpp"

namespace silofill::compare {

Figure theory_figure(const continuum::TheoryProfiles& profiles, const std::string& title);

}  // namespace silofill::compare
