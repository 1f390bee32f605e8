#include "silofill/scene/lattice_checks.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <cmath>
#include <utility>

namespace silofill::scene {

namespace {

// A problem at the key as the user wrote it, or at the top of the scene file when it took its default.
Diagnostic at_key(const Scene& scene, const std::string& key, std::string message, std::string expected) {
  const auto it = scene.given_at.find(key);
  const Scene::Position pos = it != scene.given_at.end() ? it->second : Scene::Position{scene.source, 1, 1};
  return {pos.file, pos.line, pos.column, key, std::move(message), std::move(expected)};
}

}  // namespace

std::vector<Diagnostic> lattice_problems(const Scene& scene) {
  std::vector<Diagnostic> problems;
  const double L = scene.theory.L, Q = scene.theory.Q;
  if (L != std::floor(L))
    problems.push_back(at_key(scene, "silo.L", fmt::format("{} is not a whole number of lattice columns", L),
                              "an integer, 2 <= L <= 100000"));
  else if (!(L >= 2 && L <= 1e5))
    problems.push_back(at_key(scene, "silo.L",
                              fmt::format("{:.0f} columns is outside what the lattice runs", L),
                              "an integer, 2 <= L <= 100000"));
  if (!(Q >= 0 && Q <= 1)) {
    problems.push_back(
        at_key(scene, scene.given_at.count("silo.Q") || !scene.is_mixture() ? "silo.Q" : "mixture.Q_up",
               fmt::format("{} is not a probability per step", Q),
               scene.is_mixture() ? "0 <= Q_up + Q_dn <= 1 for the lattice" : "0 <= Q <= 1 for the lattice"));
  } else if (const double steps = static_cast<double>(scene.lattice.particles) / Q;
             !(steps <= kMaxFeedSteps)) {
    // A member counts its steps in 32 bits, and one whose feed never ends would never end (issue 17).
    problems.push_back(at_key(
        scene, "silo.Q",
        fmt::format("{} feeds lattice.particles = {} in about {:.3g} steps, more than a member can run", Q,
                    scene.lattice.particles, steps),
        fmt::format("Q > 0 and particles / Q <= {:.0f}", kMaxFeedSteps)));
  }
  const lattice::LatticeParams& l = scene.lattice;
  if (scene.is_mixture()) {
    for (const auto& [name, value] : {std::pair{"mu_up", l.mu_up}, {"mu_dn", l.mu_dn}})
      if (std::isnan(value))
        problems.push_back(
            at_key(scene, fmt::format("lattice.{}", name),
                   "missing; a mixture on the lattice needs the friction of each species",
                   "lattice.mu_up and lattice.mu_dn, probabilities; docs/calibration.md gives the "
                   "angle of repose of each mu"));
    if (l.mu_up < l.mu_dn)
      problems.push_back(at_key(scene, "lattice.mu_up",
                                fmt::format("{} is less than lattice.mu_dn = {}", l.mu_up, l.mu_dn),
                                "mu_up >= mu_dn: up is the stickier species, physics.md §0"));
  }
  return problems;
}

std::optional<lattice::LatticeParams> lattice_params_of(const Scene& scene, std::ostream& err) {
  const std::vector<Diagnostic> problems = lattice_problems(scene);
  for (const Diagnostic& d : problems) fmt::print(err, "{}\n", d.format());
  if (!problems.empty()) return std::nullopt;
  const double L = scene.theory.L, Q = scene.theory.Q;
  const bool mixture = scene.is_mixture();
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

}  // namespace silofill::scene
