// Internal: `silofill bench lattice [SCENE] --out DIR` (issue 7), what the lattice half's accuracy costs in
// time. Three measurements on one scene (default: the run default, mixture-small):
//   - ensemble size: 4, 8, 16, ... max_members members (fewer than 4 give no bootstrap error worth the name)
//   at the scene's run length, one growing ensemble;
//   - run length: length_members members at 1/2, 1, 2 and 4 x lattice.particles;
//   - systematic shifts: the scene with one thing changed (default: the silo twice as wide with four times
//     the particles, the measuring window opened twice as late, the other collision set), each on
//     systematic_members members, against the first systematic_members members of the first series (the
//     same count: the estimates themselves may depend on it).
// For r (a mixture only), theta_rep and v0, each point's standard error is the one `silofill run` reports
// (the same fits and bootstrap), against the lattice wall time it took. Outputs: DIR/bench-lattice.csv
// (every point), DIR/systematics.csv, DIR/bench-lattice.png (standard error against time on log axes, with
// the fitted 1/sqrt(t) law and each systematic shift as a level the law runs into), DIR/bench-lattice.json
// (the laws' fitted exponents and the time at which each systematic error takes over). Times differ
// between runs; values and errors do not.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "silofill/study/run.hpp"

namespace silofill::study {

struct LatticeBenchOptions {
  RunOptions run;  // scene, --set, --out (default out/bench-lattice), --threads, --bootstrap, --seed
  // The member counts the user gave; each one not given is 64 / 8 / 16, or with --quick 16 / 4 / 4.
  std::optional<int> max_members, length_members, systematic_members;
  // "NAME:table.key=value,table.key=value" (repeatable); empty: the three defaults above.
  std::vector<std::string> systematics;
  bool quick = false;  // run lengths 1 and 2 x, and smaller member counts where none is given (for tests)
};

int lattice_bench_command(const LatticeBenchOptions& options, std::ostream& out, std::ostream& err);

}  // namespace silofill::study
