#include "lattice_setup.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>

namespace silofill::app {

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
  }
  if (scene.is_mixture()) {
    fmt::print(err,
               "{}: mixture: the lattice runs one species for now (expected no [mixture] table; mixtures "
               "on the lattice come with issue 5)\n",
               scene.source);
    ok = false;
  }
  if (!ok) return std::nullopt;
  lattice::LatticeParams p = scene.lattice;
  p.columns = static_cast<int>(L);
  p.Q = Q;
  p.friction_on = p.mu > 0 || p.mu_wall > 0;
  p.gravity_on = p.gravity_on && p.g > 0;
  return p;
}

std::string result_relevant_command_line(const std::string& command_line) {
  std::istringstream in(command_line);
  std::string word, out;
  while (in >> word) {
    if (word == "--threads") {
      in >> word;
      continue;
    }
    if (word.rfind("--threads=", 0) == 0) continue;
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
