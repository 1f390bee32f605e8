#include "target_ensemble.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>

namespace silofill::study {

std::optional<Target> parse_target(std::string_view text, const std::vector<std::string>& known,
                                   std::string& error) {
  const std::size_t eq = text.find('=');
  const std::string_view key = text.substr(0, eq);
  auto names = [&] {
    std::string s;
    for (const std::string& k : known) s += (s.empty() ? "" : ", ") + k + "_err";
    return s;
  };
  if (eq == std::string_view::npos || key.size() < 5 || key.substr(key.size() - 4) != "_err") {
    error = fmt::format("--target {}: expected NAME_err=VALUE, NAME one of {}", text, names());
    return std::nullopt;
  }
  const std::string quantity(key.substr(0, key.size() - 4));
  if (std::find(known.begin(), known.end(), quantity) == known.end()) {
    error = fmt::format("--target {}: unknown quantity '{}'; expected one of {}", text, quantity, names());
    return std::nullopt;
  }
  const std::string_view v = text.substr(eq + 1);
  double value = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), value);
  if (ec != std::errc() || end != v.data() + v.size() || !(value > 0) || !std::isfinite(value)) {
    error = fmt::format("--target {}: the value '{}' is not a positive number", text, v);
    return std::nullopt;
  }
  return Target{quantity, value};
}

int next_member_count(int n, double se, double target, int max_members) {
  if (n >= max_members) return max_members;
  long want = 2L * n;
  if (std::isfinite(se) && se > 0) {
    const double needed = std::ceil(n * (se / target) * (se / target));
    want = static_cast<long>(std::min(needed, 2.0 * n));
  }
  return static_cast<int>(std::clamp<long>(want, n + 1, max_members));
}

TargetOutcome run_to_target(
    lattice::LatticeParams params, int threads, const std::vector<Target>& targets, int first,
    int max_members, const std::function<std::vector<double>(const lattice::EnsembleProfiles&)>& errors,
    const std::atomic<bool>* stop, std::ostream& log) {
  using Clock = std::chrono::steady_clock;
  TargetOutcome out;
  lattice::EnsembleControl control;
  control.stop = stop;
  int n = std::clamp(first, 2, max_members);
  double member_seconds = 0;  // wall time per member on these threads
  for (;;) {
    const auto start = Clock::now();
    const int before = static_cast<int>(std::count_if(control.finished.begin(), control.finished.end(),
                                                      [](const auto& m) { return m.has_value(); }));
    params.members = n;
    lattice::run_members(params, threads, control);
    const double run_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (n > before) member_seconds = run_seconds / (n - before);
    std::vector<lattice::MemberProfiles> members;
    for (const auto& m : control.finished) members.push_back(*m);
    out.ensemble = lattice::combine_members(params, std::move(members));
    TargetRound round;
    round.members = n;
    round.errors = errors(out.ensemble);
    round.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    out.rounds.push_back(round);
    bool reached = true;
    int next = n;
    std::string status;
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const double se = round.errors[k];
      const bool ok = std::isfinite(se) && se <= targets[k].value;
      reached = reached && ok;
      if (!ok) next = std::max(next, next_member_count(n, se, targets[k].value, max_members));
      status += fmt::format("{}{}_err = {:.3g} (target {:.3g})", status.empty() ? "" : ", ",
                            targets[k].quantity, se, targets[k].value);
    }
    if (reached) {
      fmt::print(log, "silofill run: {} members: {}: target reached\n", n, status);
      out.reached = true;
      return out;
    }
    if (n >= max_members) {
      fmt::print(log, "silofill run: {} members: {}: target not reached within --max-members {}\n", n, status,
                 max_members);
      return out;
    }
    // The final count if the 1/sqrt(n) law holds, for the remaining-time estimate.
    int final_n = n;
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const double se = round.errors[k];
      if (std::isfinite(se) && se > targets[k].value)
        final_n = std::max(final_n, static_cast<int>(std::min<double>(
                                        max_members, std::ceil(n * std::pow(se / targets[k].value, 2)))));
    }
    fmt::print(log, "silofill run: {} members: {}; next {} members, about {} in all (~{:.0f} s more)\n", n,
               status, next, final_n, member_seconds * (final_n - n) + round.seconds - run_seconds);
    n = next;
  }
}

}  // namespace silofill::study
