#include "lattice_setup.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

namespace silofill::app {

int thread_count(const std::optional<int>& requested) {
  if (requested) return *requested;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::optional<lattice::LatticeParams> lattice_params_of(const Scene& scene, std::ostream& err) {
  bool ok = true;
  const double L = scene.theory.L, Q = scene.theory.Q;
  if (!(L == std::floor(L) && L >= 2 && L <= 1e5)) {
    fmt::print(
        err,
        "{}: silo.L: {} is not a whole number of lattice columns (expected an integer, 2 <= L <= 100000)\n",
        scene.source, L);
    ok = false;
  }
  if (!(Q >= 0 && Q <= 1)) {
    fmt::print(err, "{}: silo.Q: {} is not a probability per step (expected 0 <= Q <= 1 for the lattice)\n",
               scene.source, Q);
    ok = false;
  } else if (const double steps = static_cast<double>(scene.lattice.particles) / Q;
             !(steps <= kMaxFeedSteps)) {
    // A member counts its steps in 32 bits, and one whose feed never ends would never end (issue 17).
    fmt::print(
        err,
        "{}: silo.Q: {} feeds lattice.particles = {} in about {:.3g} steps, more than a member can run "
        "(expected Q > 0 and particles / Q <= {:.0f})\n",
        scene.source, Q, scene.lattice.particles, steps, kMaxFeedSteps);
    ok = false;
  }
  const lattice::LatticeParams& l = scene.lattice;
  const bool mixture = scene.is_mixture();
  if (!mixture) {
    for (const auto& [name, value] : {std::pair{"mu_up", l.mu_up},
                                      {"mu_dn", l.mu_dn},
                                      {"mu_up_dn", l.mu_up_dn},
                                      {"mu_dn_up", l.mu_dn_up}})
      if (!std::isnan(value)) {
        fmt::print(err,
                   "{}: lattice.{}: a friction of two species in a one-species scene (expected a [mixture] "
                   "table, or lattice.mu alone)\n",
                   scene.source, name);
        ok = false;
      }
  } else {
    for (const auto& [name, value] : {std::pair{"mu_up", l.mu_up}, {"mu_dn", l.mu_dn}})
      if (std::isnan(value)) {
        fmt::print(err,
                   "{}: lattice.{}: missing; a mixture on the lattice needs the friction of each species "
                   "(expected lattice.mu_up and lattice.mu_dn, probabilities; docs/calibration.md gives the "
                   "angle of repose of each mu)\n",
                   scene.source, name);
        ok = false;
      }
    if (l.mu_up < l.mu_dn) {
      fmt::print(err,
                 "{}: lattice.mu_up: {} is less than lattice.mu_dn = {} (expected mu_up >= mu_dn: up is the "
                 "stickier species, physics.md §0)\n",
                 scene.source, l.mu_up, l.mu_dn);
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  lattice::LatticeParams p = scene.lattice;
  p.columns = static_cast<int>(L);
  p.Q = Q;
  p.two_species = mixture;
  bool any_friction = p.mu_wall > 0;
  if (mixture) {
    p.Q_up = scene.theory.mixture->Q_up;
    p.Q_dn = scene.theory.mixture->Q_dn;
    for (const auto& row : lattice::friction_matrix(p))
      for (double mu : row) any_friction = any_friction || mu > 0;
  } else {
    any_friction = any_friction || p.mu > 0;
  }
  p.friction_on = any_friction;
  p.gravity_on = p.gravity_on && p.g > 0;
  return p;
}

std::string result_relevant_command_line(const std::string& command_line) {
  std::istringstream in(command_line);
  std::string word, out;
  while (in >> word) {
    // Options that do not change the results: the thread count, checkpointing, resuming.
    if (word == "--threads" || word == "--checkpoint-every") {
      in >> word;
      continue;
    }
    if (word.rfind("--threads=", 0) == 0 || word.rfind("--checkpoint-every=", 0) == 0 || word == "--resume")
      continue;
    out += (out.empty() ? "" : " ") + word;
  }
  return out;
}

namespace {
double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
std::mutex progress_mutex;
}  // namespace

Progress::Progress(std::string what)
    : what_(std::move(what)), enabled_(::isatty(STDERR_FILENO) != 0), start_(now_seconds()) {}

void Progress::operator()(int done, int total) {
  if (!enabled_) return;
  std::lock_guard lock(progress_mutex);
  const double elapsed = now_seconds() - start_;
  const double eta = done > 0 ? elapsed * (total - done) / done : 0.0;
  fmt::print(stderr, "\r{}: {}/{} members, {:.0f} s elapsed, ETA {:.0f} s   {}", what_, done, total, elapsed,
             eta, done == total ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace silofill::app
