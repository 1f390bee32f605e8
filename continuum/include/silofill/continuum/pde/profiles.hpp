// Profiles of a PDE state, on the points where the scheme's values live (physics.md §3 case 18): with the
// upwind scheme R_i and the exchange slope of cell i belong to the face x_{i-1/2}, so the rows are the
// interior faces x_{1/2} ... x_{N-3/2}; with MUSCL they are cell averages and the rows are the centres
// x_2 ... x_{N-1}. The wall cell is left out (it only receives and deposits), and with MUSCL cell 1 too: its
// reconstruction is first order, so its values are those of its face x_{1/2} (one species: R and theta
// there exactly, 1/3 and 0.6 rad off the closed form at its centre for continuum-mono.toml at N = 400). h is measured from the
// pouring wall, h(L) = 0 (docs/conventions.md), extrapolated with the last cell's slope.
#pragma once

#include <string>
#include <vector>

#include "silofill/continuum/pde/problem.hpp"

namespace silofill::continuum::pde {

// phi = Gamma_s / sum Gamma is reported only where |sum Gamma| > kDepositFloor Q/L; elsewhere (ahead of
// the toe, or where deposition and erosion balance) it is NaN: the composition of nothing is undefined.
inline constexpr double kDepositFloor = 1e-9;

struct PdeProfiles {
  std::string located;  // "faces" or "centres"
  std::vector<double> x, h, theta, R, v;
  std::vector<double> R_up, R_dn, phi_up, phi_dn;  // mixtures: phi = Gamma_s / sum Gamma (the deposit)
};

PdeProfiles profiles(const Problem& p, const std::vector<double>& y);

}  // namespace silofill::continuum::pde
