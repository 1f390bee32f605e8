// Accuracy targets for `silofill run --target NAME_err=VALUE` (issue 7): the ensemble grows until the
// standard error of every targeted headline number is at most its target. After each round the errors are
// estimated on the members so far (the comparison with a short bootstrap, as the run's own errors are) and
// the members still needed predicted from the 1/sqrt(n) law, n_needed = n (se/target)^2; the next round
// runs up to that (at most twice the current count, at least one more member). Each member is a pure
// function of (scene, seed, index), and the rounds depend only on the errors, never on the thread count,
// so a targeted run is as reproducible as a fixed one.
#pragma once

#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "silofill/lattice/ensemble.hpp"

namespace silofill::study {

struct Target {
  std::string quantity;  // a headline number, e.g. "r" for "r_err=0.01"
  double value = 0;      // the standard error asked for, > 0
};

// "r_err=0.01" -> {"r", 0.01}; empty with `error` set for anything else (unknown quantity, value <= 0 or
// not a number). `known` lists the quantities a target may name.
std::optional<Target> parse_target(std::string_view text, const std::vector<std::string>& known,
                                   std::string& error);

// The member count of the next round: n (se/target)^2 rounded up, capped at 2 n and max_members, and at
// least n + 1 (unless n = max_members). se not finite (the quantity undefined on n members): 2 n.
int next_member_count(int n, double se, double target, int max_members);

struct TargetRound {
  int members = 0;
  std::vector<double> errors;  // one per target, at this count
  double seconds = 0;          // wall time of the round (members and the error estimate)
};

struct TargetOutcome {
  bool reached = false;
  std::vector<TargetRound> rounds;
  lattice::EnsembleProfiles ensemble;
};

// Runs rounds from `first` members until every error is at most its target or max_members is reached.
// `errors` gives one standard error per target for an ensemble. Prints each round and the predicted
// remaining time to `log`. Throws lattice::Interrupted when `stop` is set during a round.
TargetOutcome run_to_target(
    lattice::LatticeParams params, int threads, const std::vector<Target>& targets, int first,
    int max_members, const std::function<std::vector<double>(const lattice::EnsembleProfiles&)>& errors,
    const std::atomic<bool>* stop, std::ostream& log);

}  // namespace silofill::study
