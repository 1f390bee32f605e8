// The paper's Fig. 2b: every node of a mixture's final state that holds particles, coloured by the species
// in the majority there (lattice/snapshot.hpp: kUpMajority, kDnMajority, kTied), as a plot_png figure.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "silofill/compare/plot_profiles.hpp"

namespace silofill::compare {

// cells[row * columns + column], row 0 at the bottom (lattice::species_snapshot). The figure is
// pixels_per_column times the silo's width (and as much per row height), clamped to a sensible size.
Figure species_snapshot_figure(const std::vector<std::uint8_t>& cells, int columns, const std::string& title,
                               int pixels_per_column = 3);

}  // namespace silofill::compare
