// Internal: the exchange-law angle of a lattice ensemble (compare/exchange_law_fit.hpp) over [0.1 L, 0.9 L],
// beside the window slope that `lattice` and `calibrate` have always reported. The window slope is what a
// finite pile shows; the law's theta_rep is the angle at which the exchange vanishes, a material angle when
// the medium is local (docs/calibration.md, "Is the lattice local?").
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "silofill/compare/exchange_law_fit.hpp"
#include "silofill/lattice/ensemble.hpp"
#include "silofill/lattice/lattice_params.hpp"

namespace silofill::app {

// With one member, or where a column of the window has no positive standard error over the members (a few
// members with identical windowed slopes), the errors come from the scatter about the law (unit weights,
// covariance scaled by chi2/dof).
struct PileExchangeLaw {
  std::optional<compare::ExchangeLawFit> fit;
  bool errors_from_scatter = false;  // then there is no chi2 against standard errors either
  // When there is no fit: why (a column without rolling grains in the window; a law with no deficit, K <= 0,
  // or an angle outside (0, 90) deg, which does not describe the pile).
  std::string why_not;
};

PileExchangeLaw pile_exchange_law(const lattice::EnsembleProfiles& e, const lattice::LatticeParams& params);

// summary.json's "exchange_law": theta_rep_deg(_err), K(_err), gamma(_err), chi2_per_dof, points, window,
// meaning; or {"fitted": false, "why_not": ...}.
nlohmann::ordered_json exchange_law_json(const PileExchangeLaw& law);

}  // namespace silofill::app
