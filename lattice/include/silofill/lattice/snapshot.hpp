// Pictures of a silo's state, one cell per node (cells[row * columns + column], row 0 = the first row above
// the floor, up to the highest occupied row plus a margin): like the paper's Fig. 2a (what a node holds) and,
// for two species, Fig. 2b (which species is in the majority at a node).
#pragma once

#include <cstdint>
#include <vector>

namespace silofill::lattice {

class Silo;

// 0 empty, 1 bulk, 2 moving, 3 unsupported rest.
std::vector<std::uint8_t> snapshot_cells(const Silo& silo);

enum SpeciesCell : std::uint8_t { kEmptyCell = 0, kUpMajority = 1, kDnMajority = 2, kTied = 3 };
// The majority species of every particle at a node (movers and rest alike).
std::vector<std::uint8_t> species_snapshot_cells(const Silo& silo);

}  // namespace silofill::lattice
