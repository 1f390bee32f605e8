// Internal: the exchange-law angle of a lattice ensemble for `lattice`, `calibrate` and `run`
// (compare/pile_exchange_law.hpp), with the lattice's own L, Q and slope window, and its summary.json form.
#pragma once

#include <nlohmann/json.hpp>

#include "silofill/compare/pile_exchange_law.hpp"
#include "silofill/lattice/ensemble.hpp"
#include "silofill/lattice/lattice_params.hpp"

namespace silofill::study {

using compare::PileExchangeLaw;

inline PileExchangeLaw pile_exchange_law(const lattice::EnsembleProfiles& e,
                                         const lattice::LatticeParams& params) {
  return compare::pile_exchange_law(e, params.columns, params.Q, params.slope_window);
}

// summary.json's "exchange_law": theta_rep_deg(_err), K(_err), gamma(_err), chi2_per_dof, points, window,
// meaning; or {"fitted": false, "why_not": ...}.
nlohmann::ordered_json exchange_law_json(const PileExchangeLaw& law);

}  // namespace silofill::study
