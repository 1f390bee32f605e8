// Internal: turning a loaded scene into lattice parameters, with the checks only the lattice needs.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "silofill/app/scene.hpp"
#include "silofill/lattice/lattice_params.hpp"

namespace silofill::app {

// The most steps a member may need to feed its particles at the mean rate Q (particles / Q): half the
// 32-bit step counter, so that the transient and the wait for a blocked entry slot still fit.
inline constexpr double kMaxFeedSteps = 2147483648.0;

// What the lattice needs beyond the scene schema, at the key as written: silo.L a whole number of columns
// (2 <= L <= 1e5), silo.Q a probability that feeds lattice.particles within kMaxFeedSteps (so Q > 0), and
// for a mixture lattice.mu_up >= lattice.mu_dn, both given. The one lattice validation: the lattice
// commands and `silofill check` (for a scene with a [lattice] table, or --for lattice) both use it.
std::vector<Diagnostic> lattice_problems(const Scene& scene);

// The scene's lattice parameters; prints each of lattice_problems to err and returns nothing if there is any.
std::optional<lattice::LatticeParams> lattice_params_of(const Scene& scene, std::ostream& err);

// The command line without the options that cannot change results (--threads), so that outputs made
// with different thread counts are byte-identical.
std::string result_relevant_command_line(const std::string& command_line);

// The --threads value, or one worker per hardware thread.
int thread_count(const std::optional<int>& requested);

// A progress line with an ETA on stderr when stderr is a terminal (silent otherwise). Thread-safe.
class Progress {
 public:
  explicit Progress(std::string what);
  void operator()(int done, int total);

 private:
  std::string what_;
  bool enabled_;
  double start_;
};

}  // namespace silofill::app
