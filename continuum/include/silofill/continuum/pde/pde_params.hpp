// Parameters of the time-dependent surface-flow integration (issue 4): grid, scheme, integrator,
// tolerances, exchange model. Filled from the scene's [continuum] table.
#pragma once

namespace silofill::continuum::pde {

struct PdeParams {};

}  // namespace silofill::continuum::pde
