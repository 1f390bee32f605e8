#include "silofill/lattice/lattice_params.hpp"

namespace silofill::lattice {

std::string_view to_string(InjectionState v) { return v == InjectionState::sw_mover ? "sw_mover" : "rest"; }
std::string_view to_string(GravityRule v) { return v == GravityRule::rotate ? "rotate" : "reflect"; }
std::string_view to_string(CollisionSet v) { return v == CollisionSet::fhp1 ? "fhp1" : "all"; }
std::string_view to_string(Reflection v) { return v == Reflection::bounce_back ? "bounce_back" : "specular"; }
std::string_view to_string(StopSite v) { return v == StopSite::in_place ? "in_place" : "on_obstacle"; }
std::string_view to_string(Support v) { return v == Support::one ? "one" : "both"; }
std::string_view to_string(RestRule v) { return v == RestRule::pass ? "pass" : "exchange"; }

std::string_view to_string(WallSupport v) { return v == WallSupport::sides ? "sides" : "floor"; }

}  // namespace silofill::lattice
