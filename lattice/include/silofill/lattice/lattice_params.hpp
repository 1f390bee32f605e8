// Parameters of the granular-media lattice gas (GMLG, physics.md §1). Every [CHOICE] of the model is a named
// variant here; the names are what scenes say and what outputs record (variants.cpp holds the name tables).
// The member initializers are the first calibration, the *old model* (no erosion, the drop feed, specular
// reflection, g = 0.15: 57.0 and 47.9 deg at mu = 0.25 and 0.152, but only at L = 200). Scenes default to
// the runners rules instead (lattice.rules, scene/src/schema.cpp; docs/calibration.md "The defaults"),
// so these initializers are what library code and the lattice's own tests get, not what a user runs.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>

namespace silofill::lattice {

// The two species of a mixture (physics.md §0): `up` is the stickier one (larger mu), `dn` the other. A
// node's species bits mark its up particles, so a one-species run, which never sets one, is all `dn`.
enum Species : int { kDn = 0, kUp = 1 };

// What a fed particle is when it enters next to the pouring wall.
enum class InjectionState { sw_mover, rest };
// Gravity on a non-bulk mover: rotate 60 deg toward down (NE->E->SE, NW->W->SW) or reflect vertically
// (NE->SE, NW->SW, E->SE, W->SW).
enum class GravityRule { rotate, reflect };
// Which mover-mover configurations collide: FHP-I (head-on pairs, symmetric triples) or every configuration
// that has another one with the same number of movers and the same momentum (FHP-III-like, movers only).
enum class CollisionSet { fhp1, all };
// A mover that does not stop at an obstacle (bulk, wall-connected or wall node): bounce back, reflect
// specularly (vertical component for diagonal moves, bounce-back for horizontal ones), or slide: turn 60 deg
// to either side (drawn), the smallest turn that keeps most of its momentum along the obstacle's surface.
enum class Reflection { bounce_back, specular, slide };
// Where a mover that stops at an obstacle comes to rest: on its own node, or on the obstacle's node when
// that node is bulk and has room (otherwise on its own).
enum class StopSite { in_place, on_obstacle };
// Support of a rest node from below: one of SW/SE bulk suffices, or both are required.
enum class Support { one, both };
// What the vessel supports: `sides` — a rest node next to a side wall is bulk and wall nodes count as
// support below (physics.md §1.4.2 as written); `floor` — only the floor supports, side walls are obstacles
// but hold nothing up (no one-grain towers along the walls); `below` — side-wall nodes support the rest node
// diagonally above them like the floor does, but being next to a wall is not enough (with Support::both a
// node against a wall then needs its one lower neighbour inside the silo).
enum class WallSupport { sides, floor, below };
// Which way an unsupported rest particle starts falling under gravity: SW or SE drawn at random, into an
// obstacle as well (`random`: the obstacle rule then decides), or only into a lower neighbour that is not an
// obstacle (`free`: with both lower neighbours static it stays at rest, held where it is).
enum class RestFall { random, free };
// A mover arriving at a node with rest particles that are not wall-connected passes through, or hands its
// momentum to one of them (exchange: the mover rests, a rest particle moves on; identical for one species).
enum class RestRule { pass, exchange };
// Erosion, the second half of the friction rule (physics.md §1.4.5): a mover that meets a static node (bulk
// or wall-connected; never the vessel) and does not stop there (probability 1 - mu) loosens it — the node
// leaves the static phase and its grains feel gravity. What the mover does then: it enters the loosened node
// keeping its direction (`pass`: its momentum is conserved), or it is reflected as from any obstacle
// (`reflect`).
enum class ErosionMover { pass, reflect };
// How long a loosened node stays out of the static phase (the support sweep and the wall connectivity leave
// it alone meanwhile): until the next step's support sweep (`sweep`), for `loose_steps` steps (`steps`), or
// until one of its grains stops again by friction or it empties (`stop`).
enum class LooseUntil { sweep, steps, stop };
// Whether a loosened node takes with it the bulk it alone supported (`unsupported`: the nodes above that no
// longer have a support leave the bulk too, upward as far as it goes) or not (`none`).
enum class ErosionSpread { none, unsupported };
// Which static nodes a mover can loosen: any bulk or wall-connected node (`any`), or only an exposed one,
// on which no static grain rests (`exposed`: neither its NW nor its NE neighbour is static), so that erosion
// takes the pile apart from its surface and never from inside.
enum class ErosionReach { any, exposed };
// How the grains of a loosened node leave it: like any unsupported rest grain (`fall`: g_loose, RestFall), or
// as runners (`run`): each restarts with g_loose into an open channel (one whose neighbour is not an
// obstacle), down first (SW, SE in random order), else sideways (W, E in random order), and it is a grain
// that has not got up to speed yet — it stops at the first obstacle it meets, until it matures (probability
// run_mature per step; a collision matures it too). A grain knocked loose is caught at the next step of a
// staircase when the steps are close, and gets away when they are far apart: the chance that erosion sets a
// grain rolling grows with the slope (docs/calibration.md, "A released grain must run before it rolls").
enum class ErosionRelease { fall, run };
// What a loosened node is to the other movers while it is out of the static phase: no obstacle (`open`: they
// enter it as any free node), or an obstacle (`obstacle`: they meet it as a static node, but cannot loosen
// it again), so that a dense rolling layer does not pass over nodes that cannot stop it.
enum class LooseNode { open, obstacle };
// Where fed particles enter (physics.md §1.4.1): `drop` — drop_height rows above the pouring-wall column's
// pile top (the feed of the first calibration); `surface` — on the node just above that column's pile top, so
// that the grain starts on the surface instead of falling onto it.
enum class Feed { drop, surface };
// Where the steady window opens (physics.md §1.5, §3 case 16): at steady_after x t_reach, with t_reach the
// first step at which the pile touches the far wall (`touch`, the first calibration's), or the first step at
// which the far wall's column is at least half as high as the pouring wall's (`half`): from then on the base
// under the slope is as thick as the slope is high, so the slope has been built across the whole width —
// a dense pile whose first grains run to the far wall as a thin sheet touches it long before that.
enum class SteadyFrom { touch, half };

struct LatticeParams {
  // The silo (from [silo]).
  int columns = 200;  // L in lattice constants = number of node columns
  double Q = 0.3;     // feed: probability per step of one particle entering

  // The paper's material parameters.
  double epsilon = 0.25;  // restitution: probability that a collision conserves energy
  double mu = 0.25;       // friction: probability that a mover arriving at an obstacle stops
  double mu_wall = 0.25;  // the same at the vessel's walls and floor

  // Calibrated [CHOICE] parameters.
  double g = 0.15;  // gravity: probability per step that a non-bulk particle feels it
  // The same for an unsupported rest particle starting to fall (a mover turning and a resting grain starting
  // to move are different events of the lattice); NaN: g.
  double g_rest = std::numeric_limits<double>::quiet_NaN();
  // The same for a rest particle on a node loosened by erosion (kLoose), a grain a rolling grain has just
  // knocked out of the static phase; NaN: g_rest. Only erosion makes loosened nodes.
  double g_loose = std::numeric_limits<double>::quiet_NaN();
  int drop_height = 6;    // rows above the local pile top where fed particles enter
  int rest_capacity = 6;  // rest particles per node (3..6); a node never holds more than 6 in all

  InjectionState injection = InjectionState::sw_mover;
  GravityRule gravity_rule = GravityRule::rotate;
  CollisionSet collision_set = CollisionSet::fhp1;
  Reflection reflection = Reflection::specular;
  StopSite stop_site = StopSite::in_place;
  Support support = Support::one;
  WallSupport wall_support = WallSupport::floor;
  RestFall rest_fall = RestFall::random;
  RestRule rest_rule = RestRule::pass;
  Feed feed = Feed::drop;
  ErosionMover erosion_mover = ErosionMover::pass;
  LooseUntil loose_until = LooseUntil::stop;
  int loose_steps = 4;  // LooseUntil::steps only
  ErosionSpread erosion_spread = ErosionSpread::unsupported;
  ErosionReach erosion_reach = ErosionReach::any;
  ErosionRelease erosion_release = ErosionRelease::fall;
  double run_mature = 0.1;  // ErosionRelease::run only: probability per step that a runner matures
  LooseNode loose_node = LooseNode::open;

  // Two species (physics.md §1.1, §1.3). The feed is one particle per step with probability Q = Q_up + Q_dn
  // (one entry slot), of species up with probability Q_up / Q. Friction is the matrix mu_ab: the probability
  // that a mover of species a stops at an obstacle holding a particle of species b. NaN means "not given":
  // mu_up and mu_dn (mu_upup and mu_dndn) fall back to mu, the cross terms mu_up_dn and mu_dn_up to the
  // mover's own value (the paper's assumption theta_ab = theta_a). A one-species run ignores all of these.
  bool two_species = false;
  double Q_up = 0.0, Q_dn = 0.0;
  double mu_up = std::numeric_limits<double>::quiet_NaN();
  double mu_dn = std::numeric_limits<double>::quiet_NaN();
  double mu_up_dn = std::numeric_limits<double>::quiet_NaN();  // an up mover at a dn particle
  double mu_dn_up = std::numeric_limits<double>::quiet_NaN();  // a dn mover at an up particle

  // Effects a scene can switch off (each off costs nothing: it selects another compiled stepper).
  bool gravity_on = true;
  bool collisions_on = true;
  bool friction_on = true;
  bool erosion_on = false;

  // The run.
  std::int64_t particles = 20000;  // particles fed per member (the run's length)
  int members = 4;                 // ensemble size
  std::uint64_t seed = 1;
  int sample_rows = 2;   // sample the profiles each time the mean height grows this many rows
  int slope_window = 5;  // columns in the windowed fit of dh/dx for theta(x)
  // The measuring window opens at steady_after x t_reach (t_reach: the pile first touches the far wall;
  // physics.md §1.5 and §3 case 16). 2, the paper's, waits one more rise time.
  int steady_after = 2;
  SteadyFrom steady_from = SteadyFrom::touch;
  // Free flight (physics.md §1.5): a non-static particle more than flight_rows rows above its column's top
  // (highest bulk row) is in free flight and counted in F(x), not in the rolling layer R(x). 0: no
  // free-flight class, every non-static particle counts in R (the first calibration's R).
  int flight_rows = 0;
};

// The resolved friction matrix, [mover species][obstacle species] (NaN fallbacks above applied).
using FrictionMatrix = std::array<std::array<double, 2>, 2>;
FrictionMatrix friction_matrix(const LatticeParams& p);

std::string_view to_string(InjectionState);
std::string_view to_string(GravityRule);
std::string_view to_string(CollisionSet);
std::string_view to_string(Reflection);
std::string_view to_string(StopSite);
std::string_view to_string(Support);
std::string_view to_string(RestRule);
std::string_view to_string(WallSupport);
std::string_view to_string(RestFall);
std::string_view to_string(ErosionMover);
std::string_view to_string(LooseUntil);
std::string_view to_string(ErosionSpread);
std::string_view to_string(ErosionReach);
std::string_view to_string(ErosionRelease);
std::string_view to_string(LooseNode);
std::string_view to_string(Feed);
std::string_view to_string(SteadyFrom);

}  // namespace silofill::lattice
