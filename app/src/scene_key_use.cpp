#include "scene_key_use.hpp"

#include <array>

namespace silofill::app {

std::optional<UnusedKey> unused_key_reason(std::string_view dotted, const Scene& scene) {
  if (scene.is_mixture() && dotted == "lattice.mu")
    return UnusedKey{"a mixture's lattice uses the friction of each species, not lattice.mu",
                     "lattice.mu_up and lattice.mu_dn in a [mixture] scene, with lattice.mu_up_dn "
                     "and lattice.mu_dn_up for the cross pairs"};
  constexpr std::array<std::string_view, 4> kTwoSpecies{"lattice.mu_up", "lattice.mu_dn", "lattice.mu_up_dn",
                                                        "lattice.mu_dn_up"};
  if (!scene.is_mixture())
    for (std::string_view k : kTwoSpecies)
      if (dotted == k)
        return UnusedKey{"a friction of two species in a one-species scene",
                         "a [mixture] table, or lattice.mu alone"};
  return std::nullopt;
}

}  // namespace silofill::app
