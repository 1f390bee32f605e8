#include <cmath>

#include "silofill/lattice/lattice_params.hpp"

namespace silofill::lattice {

FrictionMatrix friction_matrix(const LatticeParams& p) {
  auto given = [](double value, double fallback) { return std::isnan(value) ? fallback : value; };
  const double up = given(p.mu_up, p.mu), dn = given(p.mu_dn, p.mu);
  FrictionMatrix m{};
  m[kUp][kUp] = up;
  m[kUp][kDn] = given(p.mu_up_dn, up);
  m[kDn][kDn] = dn;
  m[kDn][kUp] = given(p.mu_dn_up, dn);
  return m;
}

std::string_view to_string(InjectionState v) { return v == InjectionState::sw_mover ? "sw_mover" : "rest"; }
std::string_view to_string(GravityRule v) { return v == GravityRule::rotate ? "rotate" : "reflect"; }
std::string_view to_string(CollisionSet v) { return v == CollisionSet::fhp1 ? "fhp1" : "all"; }
std::string_view to_string(Reflection v) {
  return v == Reflection::bounce_back ? "bounce_back" : v == Reflection::specular ? "specular" : "slide";
}
std::string_view to_string(StopSite v) { return v == StopSite::in_place ? "in_place" : "on_obstacle"; }
std::string_view to_string(Support v) { return v == Support::one ? "one" : "both"; }
std::string_view to_string(RestRule v) { return v == RestRule::pass ? "pass" : "exchange"; }

std::string_view to_string(WallSupport v) {
  return v == WallSupport::sides ? "sides" : v == WallSupport::floor ? "floor" : "below";
}
std::string_view to_string(RestFall v) { return v == RestFall::random ? "random" : "free"; }
std::string_view to_string(ErosionMover v) { return v == ErosionMover::pass ? "pass" : "reflect"; }
std::string_view to_string(LooseUntil v) {
  return v == LooseUntil::sweep ? "sweep" : v == LooseUntil::steps ? "steps" : "stop";
}
std::string_view to_string(ErosionSpread v) { return v == ErosionSpread::none ? "none" : "unsupported"; }
std::string_view to_string(ErosionReach v) { return v == ErosionReach::any ? "any" : "exposed"; }
std::string_view to_string(ErosionRelease v) { return v == ErosionRelease::fall ? "fall" : "run"; }
std::string_view to_string(LooseNode v) { return v == LooseNode::open ? "open" : "obstacle"; }
std::string_view to_string(Feed v) { return v == Feed::drop ? "drop" : "surface"; }
std::string_view to_string(SteadyFrom v) { return v == SteadyFrom::touch ? "touch" : "half"; }

}  // namespace silofill::lattice
