// What the lattice needs of a scene beyond the schema: the one lattice validation, used by `silofill check`
// (for a scene with a [lattice] table, or --for lattice) and by every command that runs the lattice.
#pragma once

#include <optional>
#include <ostream>
#include <vector>

#include "silofill/lattice/lattice_params.hpp"
#include "silofill/scene/scene.hpp"

namespace silofill::scene {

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

}  // namespace silofill::scene
