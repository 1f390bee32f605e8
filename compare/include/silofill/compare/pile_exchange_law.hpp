// The exchange-law angle of a lattice ensemble (exchange_law_fit.hpp) over [0.1 L, 0.9 L]: what `lattice`
// and `calibrate` report beside the window slope, and what the continuum overlay of `run` takes its theta_rep
// and gamma from (study.cpp). The window slope is what a finite pile shows; the law's theta_rep is the angle
// at which the exchange vanishes, a material angle when the medium is local (docs/calibration.md, "Is the
// lattice local?").
#pragma once

#include <optional>
#include <string>

#include "silofill/compare/exchange_law_fit.hpp"
#include "silofill/lattice/ensemble.hpp"

namespace silofill::compare {

// With one member, or where a column of the window has no positive standard error over the members (a few
// members with identical windowed slopes), the errors come from the scatter about the law (unit weights,
// covariance scaled by chi2/dof).
struct PileExchangeLaw {
  std::optional<ExchangeLawFit> fit;
  bool errors_from_scatter = false;  // then there is no chi2 against standard errors either
  // When there is no fit: why (no steady profile, a column without rolling grains in the window; a law with
  // no deficit, K <= 0, or an angle outside (0, 90) deg, which does not describe the pile).
  std::string why_not;
};

// L in columns, Q the feed (u = Q/L), stride the columns between fitted points (the slope window).
PileExchangeLaw pile_exchange_law(const lattice::EnsembleProfiles& e, double L, double Q, int stride);

}  // namespace silofill::compare
