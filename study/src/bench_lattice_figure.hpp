// Internal: bench-lattice.png of `silofill bench lattice`: for each quantity, its standard error against
// lattice wall time on log axes (ensemble size, run length, the fitted c/sqrt(t) law and each systematic
// shift as a level the law runs into), and below it the values themselves with their errors.
#pragma once

#include "bench_lattice_results.hpp"
#include "silofill/compare/plot_profiles.hpp"

namespace silofill::study {

compare::Figure bench_lattice_figure(const BenchResults& r);

}  // namespace silofill::study
