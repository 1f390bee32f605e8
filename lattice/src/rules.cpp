#include "silofill/lattice/rules.hpp"

#include <cmath>

#include "silofill/lattice/geometry.hpp"
#include "silofill/lattice/random.hpp"

namespace silofill::lattice {
namespace {

constexpr std::uint8_t E = 0, NE = 1, NW = 2, W = 3, SW = 4, SE = 5;

}  // namespace

Rules::Rules(const LatticeParams& p)
    : params(p),
      g(threshold(p.g)),
      g_rest(threshold(std::isnan(p.g_rest) ? p.g : p.g_rest)),
      g_loose(std::isnan(p.g_loose) ? g_rest : threshold(p.g_loose)),
      epsilon(threshold(p.epsilon)),
      mu(threshold(p.mu)),
      mu_wall(threshold(p.mu_wall)),
      collisions(p.collision_set),
      feed(threshold(p.Q)),
      feed_up(p.two_species ? threshold(p.Q_up) : 0) {
  runners = p.erosion_on && p.erosion_release == ErosionRelease::run;
  run_mature = threshold(p.run_mature);
  const FrictionMatrix m = friction_matrix(p);
  for (int a : {kDn, kUp}) {
    const std::uint64_t with_dn = threshold(m[a][kDn]), with_up = threshold(m[a][kUp]);
    species_mu[a][0][0] = threshold(m[a][a]);
    for (int rest = 1; rest <= kNodeCapacity; ++rest)
      for (int up = 0; up <= rest; ++up)
        species_mu[a][rest][up] =
            (static_cast<std::uint64_t>(up) * with_up + static_cast<std::uint64_t>(rest - up) * with_dn) /
            static_cast<std::uint64_t>(rest);
  }
  if (p.gravity_rule == GravityRule::rotate)
    gravity_map = {SE, E, W, SW, SW, SE};  // 60 deg toward down; SW and SE are down already
  else
    gravity_map = {SE, SE, SW, SW, SW, SE};  // vertical reflection of the upward moves; E, W fall
  if (p.reflection == Reflection::bounce_back)
    reflect_map = {W, SW, SE, E, NE, NW};
  else if (p.reflection == Reflection::specular)
    reflect_map = {W, SE, SW, E, NW, NE};  // diagonals flip their vertical component, E/W bounce back
  for (int k = 0; k < 6; ++k) {
    for (int sense = 0; sense < 2; ++sense) {
      const int s = sense == 0 ? 1 : 5;  // +60 or -60 deg
      if (p.reflection == Reflection::slide) {
        reflect_map[k] = static_cast<std::uint8_t>((k + 1) % 6);  // one of the two; the lists decide
        reflect_candidates[sense][k] = {
            static_cast<std::uint8_t>((k + s) % 6), static_cast<std::uint8_t>((k + 6 - s) % 6),
            static_cast<std::uint8_t>((k + 2 * s) % 6), static_cast<std::uint8_t>((k + 12 - 2 * s) % 6),
            static_cast<std::uint8_t>((k + 3) % 6)};
        continue;
      }
      const int r = reflect_map[k];
      std::array<int, 6> order{r, (k + 3) % 6, (r + 1) % 6, (r + 5) % 6, (r + 2) % 6, (r + 4) % 6};
      int filled = 0;
      for (int c : order) {
        bool seen = c == k;
        for (int i = 0; i < filled; ++i) seen = seen || reflect_candidates[sense][k][i] == c;
        if (!seen && filled < 5) reflect_candidates[sense][k][filled++] = static_cast<std::uint8_t>(c);
      }
    }
  }
}

}  // namespace silofill::lattice
