// Internal: the files of `silofill bench lattice` but its figure: bench-lattice.csv (every point),
// systematics.csv (one row per systematic and quantity) and bench-lattice.json (the laws' fitted exponents,
// the base and the shifts, and when each systematic error takes over).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_lattice_results.hpp"
#include "silofill/compare/profile_table.hpp"

namespace silofill::study {

// header: the provenance lines every table starts with.
compare::ProfileTable bench_points_table(const BenchResults& r, const std::vector<std::string>& header,
                                         int bootstrap);
compare::ProfileTable bench_systematics_table(const BenchResults& r, const std::vector<std::string>& header);
nlohmann::ordered_json bench_lattice_json(const BenchResults& r, const std::string& command_line,
                                          int bootstrap);

}  // namespace silofill::study
