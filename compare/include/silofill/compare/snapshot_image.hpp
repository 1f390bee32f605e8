// A picture of the silo like the paper's Fig. 2a: one pixel per lattice node, coloured by what it holds.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace silofill::compare {

// cells[row * columns + column], row 0 at the bottom; values 0 empty, 1 bulk, 2 moving, 3 unsupported rest.
// Writes a PNG through gnuplot, atomically; throws OutputError on failure.
void plot_snapshot(const std::filesystem::path& path, const std::vector<std::uint8_t>& cells, int columns,
                   const std::string& title);

}  // namespace silofill::compare
