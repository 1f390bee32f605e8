#include "key_use.hpp"

#include <array>

namespace silofill::scene {
namespace {

bool one_of(std::string_view key, std::initializer_list<std::string_view> keys) {
  for (std::string_view k : keys)
    if (key == k) return true;
  return false;
}

}  // namespace

std::optional<UnusedKey> unused_key_reason(std::string_view dotted, const Scene& scene) {
  const lattice::LatticeParams& l = scene.lattice;
  if (scene.is_mixture() && dotted == "lattice.mu")
    return UnusedKey{"a mixture's lattice uses the friction of each species, not lattice.mu",
                     "lattice.mu_up and lattice.mu_dn in a [mixture] scene, with lattice.mu_up_dn "
                     "and lattice.mu_dn_up for the cross pairs"};
  if (!scene.is_mixture() &&
      one_of(dotted, {"lattice.mu_up", "lattice.mu_dn", "lattice.mu_up_dn", "lattice.mu_dn_up"}))
    return UnusedKey{"a friction of two species in a one-species scene",
                     "a [mixture] table, or lattice.mu alone"};
  if (dotted == "lattice.drop_height" && l.feed != lattice::Feed::drop)
    return UnusedKey{"the drop height of the drop feed, and this scene's lattice.feed is \"surface\"",
                     "lattice.feed = \"drop\" with it, or no lattice.drop_height"};
  if (!l.erosion_on && one_of(dotted, {"lattice.loose_until", "lattice.loose_steps", "lattice.erosion_spread",
                                       "lattice.erosion_reach", "lattice.erosion_release",
                                       "lattice.run_mature", "lattice.loose_node", "lattice.g_loose"}))
    return UnusedKey{"a rule of erosion, and this scene's lattice.erosion is \"off\"",
                     "lattice.erosion = \"pass\" or \"reflect\" with it, or no such key"};
  if (dotted == "lattice.run_mature" && l.erosion_release != lattice::ErosionRelease::run)
    return UnusedKey{"how runners mature, and this scene's lattice.erosion_release is \"fall\"",
                     "lattice.erosion_release = \"run\" with it, or no lattice.run_mature"};
  if (dotted == "lattice.loose_steps" && l.loose_until != lattice::LooseUntil::steps)
    return UnusedKey{
        "the steps a node stays loose under lattice.loose_until = \"steps\", which this scene "
        "does not use",
        "lattice.loose_until = \"steps\" with it, or no lattice.loose_steps"};
  if ((dotted == "theory.theta_n" || dotted == "theory.theta_n_deg") &&
      scene.theory.flow == continuum::FlowModel::thin)
    return UnusedKey{"the neutral angle of thick flow, and this scene's theory.flow is \"thin\"",
                     "theory.flow = \"thick\" with it, or no theory.theta_n"};
  return std::nullopt;
}

}  // namespace silofill::scene
