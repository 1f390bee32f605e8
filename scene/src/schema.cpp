// The scene schema: every table and key with its type, unit, default and accepted range, and the
// value checks that apply them. Order here is the order of docs/scenes.md and of resolved_parameters.
#include "schema.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace silofill::scene::schema {
namespace {

using continuum::FlowModel;
using continuum::RtForm;
using continuum::SlopeModel;

double num(const Value& v) { return std::get<double>(v); }
const std::string& str(const Value& v) { return std::get<std::string>(v); }
std::string show_double(double x) { return fmt::format("{:.17g}", x); }

// The loader engages the mixture before it applies any mixture key; emplacing here as well keeps a
// stray call from dereferencing an empty optional.
continuum::MixtureParams& mix(Scene& s) {
  if (!s.theory.mixture) s.theory.mixture.emplace();
  return *s.theory.mixture;
}
const continuum::MixtureParams& mix(const Scene& s) {
  static const continuum::MixtureParams none;
  return s.theory.mixture ? *s.theory.mixture : none;
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The `erosion` key: "off" or the mover's variant.
std::string_view erosion_name(const lattice::LatticeParams& p) {
  return p.erosion_on ? lattice::to_string(p.erosion_mover) : std::string_view("off");
}

// A collision-matrix entry: NaN (the key's default) leaves it to the preset.
void set_entry(std::optional<double>& entry, double x) {
  entry = std::isnan(x) ? std::nullopt : std::optional<double>(x);
}
std::string show_entry(const std::optional<double>& entry) { return entry ? show_double(*entry) : "preset"; }

// One row per key, laid out for reading as a table rather than in the formatter's style.
// clang-format off
std::vector<TableSpec> build_tables() {
  std::vector<TableSpec> t;
  t.push_back({"scene", false,
               "Identification of the scene; both keys are copied into every output header.", {
    {.table = "scene", .name = "name", .type = Type::string, .default_doc = "file name without .toml",
     .description = "Short name of the scene.",
     .apply = [](Scene& s, const Value& v) { s.name = str(v); },
     .show = [](const Scene& s) { return s.name; }},
    {.table = "scene", .name = "description", .type = Type::string, .default_value = Value{std::string()},
     .default_doc = "\"\"", .description = "One-line description of the scene.",
     .apply = [](Scene& s, const Value& v) { s.description = str(v); },
     .show = [](const Scene& s) { return s.description; }},
  }});
  t.push_back({"silo", false, "Geometry and feed of the silo.", {
    {.table = "silo", .name = "L", .type = Type::floating, .bound = Bound::positive, .need = Need::required,
     .unit = "lattice constants",
     .description = "Silo width: distance between the pouring wall and the far wall.",
     .apply = [](Scene& s, const Value& v) { s.theory.L = num(v); },
     .show = [](const Scene& s) { return show_double(s.theory.L); }},
    {.table = "silo", .name = "Q", .type = Type::floating, .bound = Bound::positive_flux,
     .need = Need::required_without_mixture, .default_doc = "Q_up + Q_dn of a [mixture]",
     .unit = "particles per update step", .cross_rule = "with a [mixture]: Q = Q_up + Q_dn",
     .description = "Total feed poured next to the pouring wall.",
     .apply = [](Scene& s, const Value& v) { s.theory.Q = num(v); },
     .show = [](const Scene& s) { return show_double(s.theory.Q); }},
  }});
  t.push_back({"theory", false, "Parameters of the continuum (BCRE / Boutreux-de Gennes) theory.", {
    {.table = "theory", .name = "v0", .type = Type::floating, .bound = Bound::positive,
     .default_value = Value{0.9}, .default_doc = "0.9", .unit = "lattice units per step",
     .description = "Rolling velocity at theta = theta_rep.",
     .apply = [](Scene& s, const Value& v) { s.theory.v0 = num(v); },
     .show = [](const Scene& s) { return show_double(s.theory.v0); }},
    {.table = "theory", .name = "gamma", .type = Type::floating, .bound = Bound::positive,
     .default_value = Value{1.0}, .default_doc = "1.0", .unit = "per radian per step (thin flow)",
     .description = "Exchange rate between the rolling and the static phase.",
     .apply = [](Scene& s, const Value& v) { s.theory.gamma = num(v); },
     .show = [](const Scene& s) { return show_double(s.theory.gamma); }},
    {.table = "theory", .name = "theta_rep", .type = Type::angle, .bound = Bound::angle,
     .default_value = Value{degrees_to_radians(57.0)}, .default_doc = "57 deg = 0.99483767363676778",
     .unit = "rad", .description = "Angle of repose.",
     .apply = [](Scene& s, const Value& v) { s.theory.theta_rep = num(v); },
     .show = [](const Scene& s) { return show_double(s.theory.theta_rep); }},
    {.table = "theory", .name = "lambda", .type = Type::floating, .bound = Bound::any,
     .default_value = Value{0.0}, .default_doc = "0", .unit = "lattice units per step per radian",
     .cross_rule = "0 when flow = \"thick\"",
     .description = "Velocity correction: v(theta) = v0 + lambda (theta - theta_rep); 0 keeps v constant.",
     .apply = [](Scene& s, const Value& v) { s.theory.lambda = num(v); },
     .show = [](const Scene& s) { return show_double(s.theory.lambda); }},
    {.table = "theory", .name = "rt_form", .type = Type::choice, .default_value = Value{std::string("paper")},
     .default_doc = "\"paper\"", .choices = {"paper", "minus", "conservative"},
     .description = "How the velocity correction enters the steady state: \"paper\" R + A ln(R v0/Q) = "
                    "Q x/(v0 L) (Eq. 3); \"minus\" R - A ln(R v0/Q) = Q x/(v0 L); \"conservative\" "
                    "d(v R)/dx = Q/L.",
     .apply = [](Scene& s, const Value& v) { s.theory.rt_form = *continuum::rt_form_from_string(str(v)); },
     .show = [](const Scene& s) { return std::string(continuum::to_string(s.theory.rt_form)); }},
    {.table = "theory", .name = "flow", .type = Type::choice, .default_value = Value{std::string("thin")},
     .default_doc = "\"thin\"", .choices = {"thin", "thick"},
     .description = "Exchange term: \"thin\" gamma (theta_rep - theta) R (Boutreux-de Gennes); \"thick\" "
                    "gamma (theta_n - theta).",
     .apply = [](Scene& s, const Value& v) { s.theory.flow = *continuum::flow_model_from_string(str(v)); },
     .show = [](const Scene& s) { return std::string(continuum::to_string(s.theory.flow)); }},
    {.table = "theory", .name = "theta_n", .type = Type::angle, .bound = Bound::angle,
     .need = Need::required_for_thick_flow, .default_value = Value{kNan}, .default_doc = "none",
     .unit = "rad", .description = "Neutral angle of thick flow; unused by thin flow.",
     .apply = [](Scene& s, const Value& v) { s.theory.theta_n = num(v); },
     // NaN marks "not given"; check_theory_params relies on it to tell thick flow that theta_n is missing.
     .show = [](const Scene& s) { return std::isnan(s.theory.theta_n) ? std::string("none")
                                                                      : show_double(s.theory.theta_n); }},
    {.table = "theory", .name = "slope", .type = Type::choice, .default_value = Value{std::string("linear")},
     .default_doc = "\"linear\"", .choices = {"linear", "tan"},
     .cross_rule = "\"tan\" with thin flow: theta_rep - v0/(gamma x_min) > -pi/2",
     .description = "Angle and height profile: \"linear\" theta = dh/dx (small slopes); \"tan\" "
                    "tan(theta) = dh/dx (the paper's measured slope).",
     .apply = [](Scene& s, const Value& v) { s.theory.slope = *continuum::slope_model_from_string(str(v)); },
     .show = [](const Scene& s) { return std::string(continuum::to_string(s.theory.slope)); }},
    {.table = "theory", .name = "x_min", .type = Type::floating, .bound = Bound::positive,
     .default_value = Value{1.0}, .default_doc = "1.0", .unit = "lattice constants",
     .cross_rule = "x_min < silo.L",
     .description = "First grid point of the profiles: the grain-size cutoff near the far wall.",
     .apply = [](Scene& s, const Value& v) { s.theory.x_min = num(v); },
     .show = [](const Scene& s) { return show_double(s.theory.x_min); }},
    {.table = "theory", .name = "points", .type = Type::integer, .bound = Bound::count,
     .default_value = Value{std::int64_t{200}}, .default_doc = "200",
     .description = "Number of profile points in [x_min, L].",
     .apply = [](Scene& s, const Value& v) { s.theory.points = static_cast<int>(std::get<std::int64_t>(v)); },
     .show = [](const Scene& s) { return std::to_string(s.theory.points); }},
  }});
  t.push_back({"mixture", true,
               "Two species with constant angles (the paper's Eqs. 4-7). The table's presence makes the "
               "scene a mixture; then silo.Q may be left out.", {
    {.table = "mixture", .name = "Q_up", .type = Type::floating, .bound = Bound::positive_flux,
     .need = Need::required, .unit = "particles per update step",
     .description = "Feed of the stickier species, which ends up on top.",
     .apply = [](Scene& s, const Value& v) { mix(s).Q_up = num(v); },
     .show = [](const Scene& s) { return show_double(mix(s).Q_up); }},
    {.table = "mixture", .name = "Q_dn", .type = Type::floating, .bound = Bound::positive_flux,
     .need = Need::required, .unit = "particles per update step", .description = "Feed of the other species.",
     .apply = [](Scene& s, const Value& v) { mix(s).Q_dn = num(v); },
     .show = [](const Scene& s) { return show_double(mix(s).Q_dn); }},
    {.table = "mixture", .name = "theta_up", .type = Type::angle, .bound = Bound::angle,
     .need = Need::required,
     .unit = "rad", .cross_rule = "theta_up > theta_dn", .description = "Angle of the stickier species.",
     .apply = [](Scene& s, const Value& v) { mix(s).theta_up = num(v); },
     .show = [](const Scene& s) { return show_double(mix(s).theta_up); }},
    {.table = "mixture", .name = "theta_dn", .type = Type::angle, .bound = Bound::angle,
     .need = Need::required,
     .unit = "rad", .description = "Angle of the other species.",
     .apply = [](Scene& s, const Value& v) { mix(s).theta_dn = num(v); },
     .show = [](const Scene& s) { return show_double(mix(s).theta_dn); }},
    {.table = "mixture", .name = "r", .type = Type::floating, .bound = Bound::flux, .default_doc = "auto",
     .description = "Exponent of Eqs. 4-7; \"auto\" (key absent) is closure A: r = gamma psi L / Q "
                    "with psi = theta_up - theta_dn.",
     .apply = [](Scene& s, const Value& v) { mix(s).r = num(v); },
     .show = [](const Scene& s) { return mix(s).r ? show_double(*mix(s).r) : std::string("auto"); }},
  }});
  t.push_back({"lattice", false,
               "The granular-media lattice gas (`silofill lattice`, physics.md §1). silo.L is the number of node "
               "columns and silo.Q the probability per step that a particle is fed. With a [mixture] the fed "
               "particle is up with probability mixture.Q_up and dn with mixture.Q_dn per step (one entry slot), "
               "and friction is the matrix mu_up, mu_dn, mu_up_dn, mu_dn_up. Every [CHOICE] of the model "
               "is a named variant; the defaults are those of the rule set `rules` (docs/calibration.md, "
               "\"The defaults\"): a key given in the scene or by --set always wins.", {
    {.table = "lattice", .name = "rules", .type = Type::choice, .default_value = Value{std::string("runners")},
     .default_doc = "\"runners\"", .choices = {"runners", "old-model"},
     .description = "The rule set whose defaults the other [lattice] keys take: \"runners\" (erosion with "
                    "runners, the surface feed, bounce-back, g = 1: a uniform slope without a kink) or "
                    "\"old-model\" (the first calibration: no erosion, the drop feed, specular reflection, "
                    "g = 0.15), kept so that earlier results can be reproduced. The default column gives the "
                    "runners value and, where it differs, the old model's.",
     .apply = [](Scene& s, const Value& v) { s.lattice_rules = str(v); },
     .show = [](const Scene& s) { return s.lattice_rules; }},
    {.table = "lattice", .name = "epsilon", .type = Type::floating, .bound = Bound::probability,
     .default_value = Value{0.25}, .default_doc = "0.25",
     .description = "Restitution: probability that a collision conserves energy.",
     .apply = [](Scene& s, const Value& v) { s.lattice.epsilon = num(v); },
     .show = [](const Scene& s) { return show_double(s.lattice.epsilon); }},
    {.table = "lattice", .name = "mu", .type = Type::floating, .bound = Bound::probability,
     .default_value = Value{0.25}, .default_doc = "0.25",
     .description = "Friction: probability that a mover arriving at a bulk or wall-connected node stops (one "
                    "species; a mixture uses mu_up and mu_dn).",
     .apply = [](Scene& s, const Value& v) { s.lattice.mu = num(v); },
     .show = [](const Scene& s) { return show_double(s.lattice.mu); }},
    {.table = "lattice", .name = "mu_wall", .type = Type::floating, .bound = Bound::probability,
     .default_value = Value{lattice::LatticeParams{}.mu_wall}, .default_doc = "0.25",
     .description = "Wall friction: the same at the side walls and the floor. mu = mu_wall = 0 switches the "
                    "friction effect off.",
     .apply = [](Scene& s, const Value& v) { s.lattice.mu_wall = num(v); },
     .show = [](const Scene& s) { return show_double(s.lattice.mu_wall); }},
    {.table = "lattice", .name = "g", .type = Type::floating, .bound = Bound::probability,
     .default_value = Value{1.0}, .old_model = Value{lattice::LatticeParams{}.g}, .default_doc = "1",
     .description = "Gravity: probability per step that a non-bulk particle turns toward down (or starts "
                    "falling, for a rest particle). g = 0 switches gravity off.",
     .apply = [](Scene& s, const Value& v) { s.lattice.g = num(v); },
     .show = [](const Scene& s) { return show_double(s.lattice.g); }},
    {.table = "lattice", .name = "g_rest", .type = Type::floating, .bound = Bound::probability,
     .default_doc = "g",
     .description = "Probability per step that an unsupported rest particle starts falling (default: g).",
     .apply = [](Scene& s, const Value& v) { s.lattice.g_rest = num(v); },
     .show = [](const Scene& s) {
       return std::isnan(s.lattice.g_rest) ? std::string("g") : show_double(s.lattice.g_rest);
     }},
    {.table = "lattice", .name = "g_loose", .type = Type::floating, .bound = Bound::probability,
     .default_doc = "g_rest",
     .description = "Probability per step that a rest particle on a node loosened by erosion starts falling "
                    "(default: g_rest).",
     .apply = [](Scene& s, const Value& v) { s.lattice.g_loose = num(v); },
     .show = [](const Scene& s) {
       return std::isnan(s.lattice.g_loose) ? std::string("g_rest") : show_double(s.lattice.g_loose);
     }},
    {.table = "lattice", .name = "gravity", .type = Type::choice, .default_value = Value{std::string("rotate")},
     .default_doc = "\"rotate\"", .choices = {"rotate", "reflect", "off"},
     .description = "Gravity rule: \"rotate\" turns a mover 60 deg toward down (NE->E->SE, NW->W->SW); "
                    "\"reflect\" flips its vertical component (NE->SE, NW->SW, E->SE, W->SW); \"off\".",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.gravity_on = str(v) != "off";
       if (str(v) == "reflect") s.lattice.gravity_rule = lattice::GravityRule::reflect;
       if (str(v) == "rotate") s.lattice.gravity_rule = lattice::GravityRule::rotate;
     },
     .show = [](const Scene& s) {
       return s.lattice.gravity_on ? std::string(lattice::to_string(s.lattice.gravity_rule)) : std::string("off");
     }},
    {.table = "lattice", .name = "collisions", .type = Type::choice, .default_value = Value{std::string("fhp1")},
     .default_doc = "\"fhp1\"", .choices = {"fhp1", "all", "off"},
     .description = "Mover-mover collisions: \"fhp1\" head-on pairs and symmetric triples; \"all\" every "
                    "configuration with another of the same size and momentum; \"off\".",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.collisions_on = str(v) != "off";
       if (str(v) == "all") s.lattice.collision_set = lattice::CollisionSet::all;
       if (str(v) == "fhp1") s.lattice.collision_set = lattice::CollisionSet::fhp1;
     },
     .show = [](const Scene& s) {
       return s.lattice.collisions_on ? std::string(lattice::to_string(s.lattice.collision_set)) : std::string("off");
     }},
    {.table = "lattice", .name = "reflection", .type = Type::choice,
     .default_value = Value{std::string("bounce_back")},
     .old_model = Value{std::string(lattice::to_string(lattice::LatticeParams{}.reflection))},
     .default_doc = "\"bounce_back\"",
     .choices = {"bounce_back", "specular", "slide"},
     .description = "A mover that does not stop at an obstacle: \"bounce_back\" reverses; \"specular\" flips "
                    "the vertical component of a diagonal move (E/W bounce back); \"slide\" turns 60 deg to a "
                    "side drawn at random (along the obstacle's surface).",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.reflection = str(v) == "specular" ? lattice::Reflection::specular
                              : str(v) == "slide"  ? lattice::Reflection::slide
                                                   : lattice::Reflection::bounce_back;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.reflection)); }},
    {.table = "lattice", .name = "stop_site", .type = Type::choice, .default_value = Value{std::string("in_place")},
     .default_doc = "\"in_place\"", .choices = {"in_place", "on_obstacle"},
     .description = "Where a mover stopped by friction comes to rest: its own node, or the bulk node it hit "
                    "(when that has room).",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.stop_site = str(v) == "on_obstacle" ? lattice::StopSite::on_obstacle : lattice::StopSite::in_place;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.stop_site)); }},
    {.table = "lattice", .name = "support", .type = Type::choice, .default_value = Value{std::string("one")},
     .default_doc = "\"one\"", .choices = {"one", "both"},
     .description = "A rest node is bulk when one of its lower neighbours (SW, SE) is bulk, or only when both are.",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.support = str(v) == "both" ? lattice::Support::both : lattice::Support::one;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.support)); }},
    {.table = "lattice", .name = "wall_support", .type = Type::choice, .default_value = Value{std::string(lattice::to_string(lattice::LatticeParams{}.wall_support))},
     .default_doc = "\"floor\"", .choices = {"floor", "sides", "below"},
     .description = "\"sides\": a rest node next to a side wall is bulk and wall nodes support from below "
                    "(physics.md as written); \"floor\": only the floor supports (no one-grain towers along "
                    "the walls); \"below\": side-wall nodes support from below like the floor, but being next "
                    "to a wall is not enough.",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.wall_support = str(v) == "sides"   ? lattice::WallSupport::sides
                                : str(v) == "below" ? lattice::WallSupport::below
                                                    : lattice::WallSupport::floor;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.wall_support)); }},
    {.table = "lattice", .name = "rest_fall", .type = Type::choice,
     .default_value = Value{std::string("free")},
     .old_model = Value{std::string(lattice::to_string(lattice::LatticeParams{}.rest_fall))},
     .default_doc = "\"free\"",
     .choices = {"random", "free"},
     .description = "Which way an unsupported rest particle starts falling: SW or SE at random, into an "
                    "obstacle too (\"random\"), or only toward a lower neighbour that is not an obstacle "
                    "(\"free\"; held where it is when both are).",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.rest_fall = str(v) == "free" ? lattice::RestFall::free : lattice::RestFall::random;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.rest_fall)); }},
    {.table = "lattice", .name = "injection", .type = Type::choice, .default_value = Value{std::string("sw_mover")},
     .default_doc = "\"sw_mover\"", .choices = {"sw_mover", "rest"},
     .description = "What a fed particle is when it enters drop_height rows above the pile next to the pouring wall.",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.injection = str(v) == "rest" ? lattice::InjectionState::rest : lattice::InjectionState::sw_mover;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.injection)); }},
    {.table = "lattice", .name = "rest_rule", .type = Type::choice, .default_value = Value{std::string("pass")},
     .default_doc = "\"pass\"", .choices = {"pass", "exchange"},
     .description = "A mover at a node with free (not wall-connected) rest particles passes, or hands its "
                    "momentum to one of them (only species change hands).",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.rest_rule = str(v) == "exchange" ? lattice::RestRule::exchange : lattice::RestRule::pass;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.rest_rule)); }},
    {.table = "lattice", .name = "erosion", .type = Type::choice,
     .default_value = Value{std::string("reflect")},
     .old_model = Value{std::string(erosion_name(lattice::LatticeParams{}))},
     .default_doc = "\"reflect\"",
     .choices = {"pass", "reflect", "off"},
     .description = "The second half of the friction rule (paper Fig. 1b): a mover that does not stop at a "
                    "bulk or wall-connected node loosens it (the node leaves the static phase and its grains feel "
                    "gravity), then \"pass\" enters it keeping its direction or \"reflect\" is reflected as "
                    "from any obstacle; \"off\": no erosion, the mover is reflected and the bulk is permanent.",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.erosion_on = str(v) != "off";
       if (str(v) == "pass") s.lattice.erosion_mover = lattice::ErosionMover::pass;
       if (str(v) == "reflect") s.lattice.erosion_mover = lattice::ErosionMover::reflect;
     },
     .show = [](const Scene& s) { return std::string(erosion_name(s.lattice)); }},
    {.table = "lattice", .name = "loose_until", .type = Type::choice,
     .default_value = Value{std::string("steps")},
     .old_model = Value{std::string(lattice::to_string(lattice::LatticeParams{}.loose_until))},
     .default_doc = "\"steps\"",
     .choices = {"sweep", "steps", "stop"},
     .description = "How long a loosened node stays out of the static phase: until the next support sweep, "
                    "for loose_steps steps, or until one of its grains stops again by friction (or it empties).",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.loose_until = str(v) == "sweep"   ? lattice::LooseUntil::sweep
                               : str(v) == "steps" ? lattice::LooseUntil::steps
                                                   : lattice::LooseUntil::stop;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.loose_until)); }},
    {.table = "lattice", .name = "loose_steps", .type = Type::integer, .bound = Bound::int_range,
     .default_value = Value{std::int64_t{2}},
     .old_model = Value{std::int64_t{lattice::LatticeParams{}.loose_steps}},
     .default_doc = "2", .unit = "steps", .min_int = 1,
     .max_int = 1000000, .description = "Steps a loosened node stays loose (loose_until = \"steps\" only).",
     .apply = [](Scene& s, const Value& v) { s.lattice.loose_steps = static_cast<int>(std::get<std::int64_t>(v)); },
     .show = [](const Scene& s) { return std::to_string(s.lattice.loose_steps); }},
    {.table = "lattice", .name = "erosion_spread", .type = Type::choice,
     .default_value = Value{std::string(lattice::to_string(lattice::LatticeParams{}.erosion_spread))},
     .default_doc = "\"unsupported\"",
     .choices = {"none", "unsupported"},
     .description = "\"unsupported\": the bulk a loosened node alone held up leaves the bulk too (upward, as "
                    "far as it goes); \"none\": it stays bulk.",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.erosion_spread =
           str(v) == "none" ? lattice::ErosionSpread::none : lattice::ErosionSpread::unsupported;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.erosion_spread)); }},
    {.table = "lattice", .name = "erosion_reach", .type = Type::choice,
     .default_value = Value{std::string(lattice::to_string(lattice::LatticeParams{}.erosion_reach))},
     .default_doc = "\"any\"",
     .choices = {"any", "exposed"},
     .description = "Which static nodes a mover can loosen: \"any\" bulk or wall-connected node, or only an "
                    "\"exposed\" one on which no static grain rests (its NW and NE neighbours are not static).",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.erosion_reach = str(v) == "exposed" ? lattice::ErosionReach::exposed : lattice::ErosionReach::any;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.erosion_reach)); }},
    {.table = "lattice", .name = "erosion_release", .type = Type::choice,
     .default_value = Value{std::string("run")},
     .old_model = Value{std::string(lattice::to_string(lattice::LatticeParams{}.erosion_release))},
     .default_doc = "\"run\"",
     .choices = {"fall", "run"},
     .description = "How the grains of a loosened node leave it: \"fall\" like any unsupported rest grain, or "
                    "\"run\": into an open channel (down first, else sideways) as runners, which stop at the "
                    "first obstacle they meet until they mature (run_mature).",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.erosion_release = str(v) == "run" ? lattice::ErosionRelease::run : lattice::ErosionRelease::fall;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.erosion_release)); }},
    {.table = "lattice", .name = "run_mature", .type = Type::floating, .bound = Bound::probability,
     .default_value = Value{lattice::LatticeParams{}.run_mature}, .default_doc = "0.1",
     .description = "Probability per step that a runner (erosion_release = \"run\") matures into an ordinary "
                    "mover; a collision matures it too.",
     .apply = [](Scene& s, const Value& v) { s.lattice.run_mature = num(v); },
     .show = [](const Scene& s) { return show_double(s.lattice.run_mature); }},
    {.table = "lattice", .name = "loose_node", .type = Type::choice,
     .default_value = Value{std::string("obstacle")},
     .old_model = Value{std::string(lattice::to_string(lattice::LatticeParams{}.loose_node))},
     .default_doc = "\"obstacle\"",
     .choices = {"open", "obstacle"},
     .description = "What a loosened node is to the other movers while it is loose: \"open\" (they enter it) "
                    "or an \"obstacle\" (they meet it as a static node but cannot loosen it again).",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.loose_node = str(v) == "obstacle" ? lattice::LooseNode::obstacle : lattice::LooseNode::open;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.loose_node)); }},
    {.table = "lattice", .name = "feed", .type = Type::choice,
     .default_value = Value{std::string("surface")},
     .old_model = Value{std::string(lattice::to_string(lattice::LatticeParams{}.feed))},
     .default_doc = "\"surface\"",
     .choices = {"drop", "surface"},
     .description = "Where fed particles enter next to the pouring wall: \"drop\" drop_height rows above the "
                    "pile top; \"surface\" on the node just above it (drop_height is not used).",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.feed = str(v) == "surface" ? lattice::Feed::surface : lattice::Feed::drop;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.feed)); }},
    {.table = "lattice", .name = "drop_height", .type = Type::integer, .bound = Bound::int_range,
     .default_value = Value{std::int64_t{lattice::LatticeParams{}.drop_height}}, .default_doc = "6", .unit = "rows",
     .min_int = 1, .max_int = 1000, .description = "Rows above the local pile top where fed particles enter.",
     .apply = [](Scene& s, const Value& v) { s.lattice.drop_height = static_cast<int>(std::get<std::int64_t>(v)); },
     .show = [](const Scene& s) { return std::to_string(s.lattice.drop_height); }},
    {.table = "lattice", .name = "rest_capacity", .type = Type::integer, .bound = Bound::int_range,
     .default_value = Value{std::int64_t{6}}, .default_doc = "6", .unit = "particles", .min_int = 3, .max_int = 6,
     .description = "Rest particles a dissipative collision or a friction stop may pile onto one node.",
     .apply = [](Scene& s, const Value& v) { s.lattice.rest_capacity = static_cast<int>(std::get<std::int64_t>(v)); },
     .show = [](const Scene& s) { return std::to_string(s.lattice.rest_capacity); }},
    {.table = "lattice", .name = "mu_up", .type = Type::floating, .bound = Bound::probability,
     .default_doc = "none (required with a [mixture])", .cross_rule = "with a [mixture] only; mu_up >= mu_dn",
     .description = "Two species: friction mu_upup of an up mover at an up particle (the paper's mu_up); "
                    "a mixture uses mu_up, mu_dn and the cross terms instead of mu.",
     .apply = [](Scene& s, const Value& v) { s.lattice.mu_up = num(v); },
     .show = [](const Scene& s) {
       return std::isnan(s.lattice.mu_up) ? std::string("none") : show_double(s.lattice.mu_up);
     }},
    {.table = "lattice", .name = "mu_dn", .type = Type::floating, .bound = Bound::probability,
     .default_doc = "none (required with a [mixture])", .cross_rule = "with a [mixture] only",
     .description = "Two species: friction mu_dndn of a dn mover at a dn particle (the paper's mu_dn).",
     .apply = [](Scene& s, const Value& v) { s.lattice.mu_dn = num(v); },
     .show = [](const Scene& s) {
       return std::isnan(s.lattice.mu_dn) ? std::string("none") : show_double(s.lattice.mu_dn);
     }},
    {.table = "lattice", .name = "mu_up_dn", .type = Type::floating, .bound = Bound::probability,
     .default_doc = "mu_up", .cross_rule = "with a [mixture] only",
     .description = "Two species: friction of an up mover at a dn particle; by default the mover's own mu_up "
                    "(the paper's assumption theta_ab = theta_a).",
     .apply = [](Scene& s, const Value& v) { s.lattice.mu_up_dn = num(v); },
     .show = [](const Scene& s) {
       const double v = std::isnan(s.lattice.mu_up_dn) && s.is_mixture() ? s.lattice.mu_up : s.lattice.mu_up_dn;
       return std::isnan(v) ? std::string("none") : show_double(v);
     }},
    {.table = "lattice", .name = "mu_dn_up", .type = Type::floating, .bound = Bound::probability,
     .default_doc = "mu_dn", .cross_rule = "with a [mixture] only",
     .description = "Two species: friction of a dn mover at an up particle; by default the mover's own mu_dn.",
     .apply = [](Scene& s, const Value& v) { s.lattice.mu_dn_up = num(v); },
     .show = [](const Scene& s) {
       const double v = std::isnan(s.lattice.mu_dn_up) && s.is_mixture() ? s.lattice.mu_dn : s.lattice.mu_dn_up;
       return std::isnan(v) ? std::string("none") : show_double(v);
     }},
    {.table = "lattice", .name = "particles", .type = Type::integer, .bound = Bound::int_range,
     .default_value = Value{std::int64_t{20000}}, .default_doc = "20000", .unit = "particles", .min_int = 1,
     .max_int = 1'000'000'000, .description = "Particles fed per member: the length of a run.",
     .apply = [](Scene& s, const Value& v) { s.lattice.particles = std::get<std::int64_t>(v); },
     .show = [](const Scene& s) { return std::to_string(s.lattice.particles); }},
    {.table = "lattice", .name = "members", .type = Type::integer, .bound = Bound::int_range,
     .default_value = Value{std::int64_t{4}}, .default_doc = "4", .min_int = 1, .max_int = 100000,
     .description = "Ensemble size (independent silos; profiles are averaged with standard errors).",
     .apply = [](Scene& s, const Value& v) { s.lattice.members = static_cast<int>(std::get<std::int64_t>(v)); },
     .show = [](const Scene& s) { return std::to_string(s.lattice.members); }},
    {.table = "lattice", .name = "seed", .type = Type::integer, .bound = Bound::int_range,
     .default_value = Value{std::int64_t{1}}, .default_doc = "1", .min_int = 0,
     .max_int = 9'007'199'254'740'992, .description = "Random seed; with the member index it keys every random number.",
     .apply = [](Scene& s, const Value& v) { s.lattice.seed = static_cast<std::uint64_t>(std::get<std::int64_t>(v)); },
     .show = [](const Scene& s) { return std::to_string(s.lattice.seed); }},
    {.table = "lattice", .name = "sample_rows", .type = Type::integer, .bound = Bound::int_range,
     .default_value = Value{std::int64_t{2}}, .default_doc = "2", .unit = "rows", .min_int = 1, .max_int = 1000,
     .description = "The height profile is sampled each time the mean pile height grows this much (paper: about two).",
     .apply = [](Scene& s, const Value& v) { s.lattice.sample_rows = static_cast<int>(std::get<std::int64_t>(v)); },
     .show = [](const Scene& s) { return std::to_string(s.lattice.sample_rows); }},
    {.table = "lattice", .name = "slope_window", .type = Type::integer, .bound = Bound::int_range,
     .default_value = Value{std::int64_t{5}}, .default_doc = "5", .unit = "columns", .min_int = 2, .max_int = 1000,
     .description = "Columns in the windowed least-squares fit of dh/dx that gives theta(x).",
     .apply = [](Scene& s, const Value& v) { s.lattice.slope_window = static_cast<int>(std::get<std::int64_t>(v)); },
     .show = [](const Scene& s) { return std::to_string(s.lattice.slope_window); }},
    {.table = "lattice", .name = "steady_after", .type = Type::integer, .bound = Bound::int_range,
     .default_value = Value{std::int64_t{2}}, .default_doc = "2", .unit = "t_reach", .min_int = 1, .max_int = 100,
     .description = "The measuring window opens at this multiple of t_reach, the step at which the pile has "
                    "reached the far wall (steady_from; the transient toe has left; 2 waits one more rise time).",
     .apply = [](Scene& s, const Value& v) { s.lattice.steady_after = static_cast<int>(std::get<std::int64_t>(v)); },
     .show = [](const Scene& s) { return std::to_string(s.lattice.steady_after); }},
    {.table = "lattice", .name = "steady_from", .type = Type::choice,
     .default_value = Value{std::string("half")},
     .old_model = Value{std::string(lattice::to_string(lattice::LatticeParams{}.steady_from))},
     .default_doc = "\"half\"",
     .choices = {"touch", "half"},
     .description = "What t_reach is: the first step the pile touches the far wall (\"touch\"), or the first "
                    "step the far wall's column is at least half as high as the pouring wall's (\"half\": the "
                    "slope has been built across the whole width, also for a dense pile whose first grains reach "
                    "the far wall as a thin sheet).",
     .apply = [](Scene& s, const Value& v) {
       s.lattice.steady_from = str(v) == "half" ? lattice::SteadyFrom::half : lattice::SteadyFrom::touch;
     },
     .show = [](const Scene& s) { return std::string(lattice::to_string(s.lattice.steady_from)); }},
    {.table = "lattice", .name = "flight_rows", .type = Type::integer, .bound = Bound::int_range,
     .default_value = Value{std::int64_t{3}},
     .old_model = Value{std::int64_t{lattice::LatticeParams{}.flight_rows}},
     .default_doc = "3", .unit = "rows", .min_int = 0,
     .max_int = 1000,
     .description = "Free flight: a non-bulk particle more than this many rows above its column's top is "
                    "counted in F (profiles.csv) instead of the rolling layer R; 0: every non-bulk particle "
                    "counts in R.",
     .apply = [](Scene& s, const Value& v) { s.lattice.flight_rows = static_cast<int>(std::get<std::int64_t>(v)); },
     .show = [](const Scene& s) { return std::to_string(s.lattice.flight_rows); }},
  }});
  t.push_back({"continuum", false,
               "Numerics of the time-dependent surface-flow integration (`silofill continuum`); the physics "
               "comes from [silo], [theory] and [mixture].", {
    {.table = "continuum", .name = "method", .type = Type::choice,
     .default_value = Value{std::string("transient")}, .default_doc = "\"transient\"",
     .choices = {"transient", "newton"}, .cross_rule = "\"newton\": advection = \"conservative\"",
     .description = "\"transient\" integrates from an empty silo until the steady state is detected (writes the "
                    "approach); \"newton\" solves the steady equations by grid-sequenced Newton (KINSOL) from a "
                    "pseudo-transient start on the coarsest grid (a coarse transient where it stalls), and checks "
                    "the same steady criterion.",
     .apply = [](Scene& s, const Value& v) { s.pde.method = *continuum::pde::method_from_string(str(v)); },
     .show = [](const Scene& s) { return std::string(continuum::pde::to_string(s.pde.method)); }},
    {.table = "continuum", .name = "N", .type = Type::integer, .bound = Bound::count,
     .default_value = Value{std::int64_t{400}}, .default_doc = "400", .cross_rule = "N >= 4",
     .description = "Number of finite-volume cells on [0, L].",
     .apply = [](Scene& s, const Value& v) { s.pde.N = static_cast<int>(std::get<std::int64_t>(v)); },
     .show = [](const Scene& s) { return std::to_string(s.pde.N); }},
    {.table = "continuum", .name = "grid", .type = Type::choice, .default_value = Value{std::string("uniform")},
     .default_doc = "\"uniform\"", .choices = {"uniform", "geometric"},
     .description = "\"uniform\" N equal cells; \"geometric\" a first cell dx_wall at the far wall, widths growing "
                    "geometrically.",
     .apply = [](Scene& s, const Value& v) { s.pde.grid = *continuum::pde::grid_from_string(str(v)); },
     .show = [](const Scene& s) { return std::string(continuum::pde::to_string(s.pde.grid)); }},
    {.table = "continuum", .name = "dx_wall", .type = Type::floating, .bound = Bound::positive,
     .default_value = Value{1e-3}, .default_doc = "0.001", .unit = "lattice constants",
     .cross_rule = "dx_wall N < silo.L (geometric grid)", .description = "Width of the wall cell of the geometric grid.",
     .apply = [](Scene& s, const Value& v) { s.pde.dx_wall = num(v); },
     .show = [](const Scene& s) { return show_double(s.pde.dx_wall); }},
    {.table = "continuum", .name = "scheme", .type = Type::choice, .default_value = Value{std::string("upwind")},
     .default_doc = "\"upwind\"", .choices = {"upwind", "muscl"},
     .description = "\"upwind\" first order; \"muscl\" second order with minmod-limited reconstructions.",
     .apply = [](Scene& s, const Value& v) { s.pde.scheme = *continuum::pde::scheme_from_string(str(v)); },
     .show = [](const Scene& s) { return std::string(continuum::pde::to_string(s.pde.scheme)); }},
    {.table = "continuum", .name = "integrator", .type = Type::choice,
     .default_value = Value{std::string("cvode-bdf")}, .default_doc = "\"cvode-bdf\"",
     .choices = {"cvode-bdf", "arkode-imex", "arkode-erk"},
     .description = "CVODE BDF with the banded Jacobian; ARKODE IMEX (advection explicit, exchange implicit); "
                    "ARKODE explicit Runge-Kutta.",
     .apply = [](Scene& s, const Value& v) { s.pde.integrator = *continuum::pde::integrator_from_string(str(v)); },
     .show = [](const Scene& s) { return std::string(continuum::pde::to_string(s.pde.integrator)); }},
    {.table = "continuum", .name = "rtol", .type = Type::floating, .bound = Bound::positive,
     .default_value = Value{1e-8}, .default_doc = "1e-8", .description = "Relative tolerance of the integrator.",
     .apply = [](Scene& s, const Value& v) { s.pde.rtol = num(v); },
     .show = [](const Scene& s) { return show_double(s.pde.rtol); }},
    {.table = "continuum", .name = "atol", .type = Type::floating, .bound = Bound::positive,
     .default_value = Value{1e-12}, .default_doc = "1e-12",
     .description = "Absolute tolerance, relative to Q/v0 for R and to L for h.",
     .apply = [](Scene& s, const Value& v) { s.pde.atol = num(v); },
     .show = [](const Scene& s) { return show_double(s.pde.atol); }},
    {.table = "continuum", .name = "positivity", .type = Type::choice,
     .default_value = Value{std::string("constraint")}, .default_doc = "\"constraint\"",
     .choices = {"constraint", "fluxes"},
     .description = "How R >= 0 is kept: the fluxes read max(R, 0), and with \"constraint\" the integrator also "
                    "carries the inequality R >= 0 (R within round-off of 0, but the mass balance breaks at loose "
                    "atol); \"fluxes\" alone conserves mass to round-off at every tolerance, and R may dip below "
                    "0 within the tolerances.",
     .apply = [](Scene& s, const Value& v) { s.pde.positivity = *continuum::pde::positivity_from_string(str(v)); },
     .show = [](const Scene& s) { return std::string(continuum::pde::to_string(s.pde.positivity)); }},
    {.table = "continuum", .name = "advection", .type = Type::choice,
     .default_value = Value{std::string("conservative")}, .default_doc = "\"conservative\"",
     .choices = {"conservative", "nonconservative"},
     .description = "\"conservative\" d(v R)/dx (conserves mass); \"nonconservative\" v(theta) dR/dx.",
     .apply = [](Scene& s, const Value& v) { s.pde.advection = *continuum::pde::advection_from_string(str(v)); },
     .show = [](const Scene& s) { return std::string(continuum::pde::to_string(s.pde.advection)); }},
    {.table = "continuum", .name = "exchange", .type = Type::choice, .default_value = Value{std::string("dynamic")},
     .default_doc = "\"dynamic\"", .choices = {"dynamic", "pinned"},
     .cross_rule = "\"pinned\": one species only",
     .description = "\"dynamic\" Gamma from theory.flow or the closure; \"pinned\" Gamma = Q/L and theta from R "
                    "(the setting of the implicit R_t equation).",
     .apply = [](Scene& s, const Value& v) { s.pde.exchange = *continuum::pde::exchange_from_string(str(v)); },
     .show = [](const Scene& s) { return std::string(continuum::pde::to_string(s.pde.exchange)); }},
    {.table = "continuum", .name = "R_c", .type = Type::floating, .bound = Bound::positive,
     .default_value = Value{1e-3}, .default_doc = "0.001", .unit = "particles per column",
     .description = "Crossover of thick flow and closure A: the exchange is proportional to R below R_c.",
     .apply = [](Scene& s, const Value& v) { s.pde.R_c = num(v); },
     .show = [](const Scene& s) { return show_double(s.pde.R_c); }},
    {.table = "continuum", .name = "closure", .type = Type::choice, .default_value = Value{std::string("A")},
     .default_doc = "\"A\"", .choices = {"A", "B", "matrix"},
     .description = "Mixtures: \"A\" gamma (theta_a - theta) R_a / max(R, R_c) (thick); \"B\" gamma (theta_a - "
                    "theta) R_a (thin); \"matrix\" the general collision matrix (capture and amplification per "
                    "pair) with an active surface layer and the stratigraphy. The matrix with every entry "
                    "absent is the preset: closure A (matrix_flow thick) or B (thin) wherever no species is "
                    "eroded.",
     .apply = [](Scene& s, const Value& v) { s.pde.closure = *continuum::pde::closure_from_string(str(v)); },
     .show = [](const Scene& s) { return std::string(continuum::pde::to_string(s.pde.closure)); }},
    {.table = "continuum", .name = "matrix_flow", .type = Type::choice, .default_value = Value{std::string("thick")},
     .default_doc = "\"thick\"", .choices = {"thick", "thin"},
     .description = "closure = \"matrix\": rates divided by max(R, R_c) (\"thick\", as closure A) or not "
                    "(\"thin\", as closure B).",
     .apply = [](Scene& s, const Value& v) { s.pde.matrix.thick = str(v) == "thick"; },
     .show = [](const Scene& s) { return std::string(s.pde.matrix.thick ? "thick" : "thin"); }},
    {.table = "continuum", .name = "active_layer", .type = Type::floating, .bound = Bound::positive,
     .default_value = Value{1.0}, .default_doc = "1", .unit = "lattice constants",
     .description = "closure = \"matrix\": thickness of the mixed surface layer whose composition the rolling "
                    "grains meet; the stratigraphy below it is resolved to a tenth of it.",
     .apply = [](Scene& s, const Value& v) { s.pde.matrix.active_layer = num(v); },
     .show = [](const Scene& s) { return show_double(s.pde.matrix.active_layer); }},
    {.table = "continuum", .name = "gamma_up_up", .type = Type::floating, .bound = Bound::flux,
     .default_value = Value{kNan}, .default_doc = "theory.gamma", .unit = "per radian per update step",
     .description = "closure = \"matrix\": rate of rolling up grains meeting static up grains (capture below "
                    "theta_up_up, amplification above).",
     .apply = [](Scene& s, const Value& v) { set_entry(s.pde.matrix.gamma[0][0], num(v)); },
     .show = [](const Scene& s) { return show_entry(s.pde.matrix.gamma[0][0]); }},
    {.table = "continuum", .name = "gamma_up_dn", .type = Type::floating, .bound = Bound::flux,
     .default_value = Value{kNan}, .default_doc = "theory.gamma", .unit = "per radian per update step",
     .description = "closure = \"matrix\": rate of rolling up grains meeting static dn grains (capture below "
                    "theta_up_dn, amplification above).",
     .apply = [](Scene& s, const Value& v) { set_entry(s.pde.matrix.gamma[0][1], num(v)); },
     .show = [](const Scene& s) { return show_entry(s.pde.matrix.gamma[0][1]); }},
    {.table = "continuum", .name = "gamma_dn_up", .type = Type::floating, .bound = Bound::flux,
     .default_value = Value{kNan}, .default_doc = "theory.gamma", .unit = "per radian per update step",
     .description = "closure = \"matrix\": rate of rolling dn grains meeting static up grains (capture below "
                    "theta_dn_up, amplification above).",
     .apply = [](Scene& s, const Value& v) { set_entry(s.pde.matrix.gamma[1][0], num(v)); },
     .show = [](const Scene& s) { return show_entry(s.pde.matrix.gamma[1][0]); }},
    {.table = "continuum", .name = "gamma_dn_dn", .type = Type::floating, .bound = Bound::flux,
     .default_value = Value{kNan}, .default_doc = "theory.gamma", .unit = "per radian per update step",
     .description = "closure = \"matrix\": rate of rolling dn grains meeting static dn grains (capture below "
                    "theta_dn_dn, amplification above).",
     .apply = [](Scene& s, const Value& v) { set_entry(s.pde.matrix.gamma[1][1], num(v)); },
     .show = [](const Scene& s) { return show_entry(s.pde.matrix.gamma[1][1]); }},
    {.table = "continuum", .name = "theta_up_up", .type = Type::angle, .bound = Bound::angle,
     .default_value = Value{kNan}, .default_doc = "mixture.theta_up", .unit = "rad",
     .description = "closure = \"matrix\": angle below which rolling up grains stop on static up grains, "
                    "above which they dislodge them.",
     .apply = [](Scene& s, const Value& v) { set_entry(s.pde.matrix.theta[0][0], num(v)); },
     .show = [](const Scene& s) { return show_entry(s.pde.matrix.theta[0][0]); }},
    {.table = "continuum", .name = "theta_up_dn", .type = Type::angle, .bound = Bound::angle,
     .default_value = Value{kNan}, .default_doc = "mixture.theta_up", .unit = "rad",
     .description = "closure = \"matrix\": angle below which rolling up grains stop on static dn grains, "
                    "above which they dislodge them.",
     .apply = [](Scene& s, const Value& v) { set_entry(s.pde.matrix.theta[0][1], num(v)); },
     .show = [](const Scene& s) { return show_entry(s.pde.matrix.theta[0][1]); }},
    {.table = "continuum", .name = "theta_dn_up", .type = Type::angle, .bound = Bound::angle,
     .default_value = Value{kNan}, .default_doc = "mixture.theta_dn", .unit = "rad",
     .description = "closure = \"matrix\": angle below which rolling dn grains stop on static up grains, "
                    "above which they dislodge them.",
     .apply = [](Scene& s, const Value& v) { set_entry(s.pde.matrix.theta[1][0], num(v)); },
     .show = [](const Scene& s) { return show_entry(s.pde.matrix.theta[1][0]); }},
    {.table = "continuum", .name = "theta_dn_dn", .type = Type::angle, .bound = Bound::angle,
     .default_value = Value{kNan}, .default_doc = "mixture.theta_dn", .unit = "rad",
     .description = "closure = \"matrix\": angle below which rolling dn grains stop on static dn grains, "
                    "above which they dislodge them.",
     .apply = [](Scene& s, const Value& v) { set_entry(s.pde.matrix.theta[1][1], num(v)); },
     .show = [](const Scene& s) { return show_entry(s.pde.matrix.theta[1][1]); }},
    {.table = "continuum", .name = "D", .type = Type::floating, .bound = Bound::flux,
     .default_value = Value{0.0}, .default_doc = "0 (off)", .unit = "lattice constants^2 per update step",
     .description = "Diffusion of the rolling layer, D d2R/dx2 (BCRE); 0 leaves the term out.",
     .apply = [](Scene& s, const Value& v) { s.pde.D = num(v); },
     .show = [](const Scene& s) { return show_double(s.pde.D); }},
    {.table = "continuum", .name = "theta_max", .type = Type::angle, .bound = Bound::angle,
     .default_value = Value{kNan}, .default_doc = "none (off)", .unit = "rad",
     .cross_rule = "one species only",
     .description = "Spontaneous erosion (BCRE): static grains roll where the slope exceeds theta_max, "
                    "whether or not grains roll over them. Absent: no spontaneous erosion.",
     .apply = [](Scene& s, const Value& v) {
       const double x = num(v);
       s.pde.theta_max = std::isnan(x) ? std::nullopt : std::optional<double>(x);
     },
     .show = [](const Scene& s) { return s.pde.theta_max ? show_double(*s.pde.theta_max) : std::string("none"); }},
    {.table = "continuum", .name = "erosion_rate", .type = Type::floating, .bound = Bound::positive,
     .default_value = Value{1.0}, .default_doc = "1", .unit = "height per update step per radian",
     .description = "Rate of the spontaneous erosion above theta_max.",
     .apply = [](Scene& s, const Value& v) { s.pde.erosion_rate = num(v); },
     .show = [](const Scene& s) { return show_double(s.pde.erosion_rate); }},
    {.table = "continuum", .name = "kink_width", .type = Type::floating, .bound = Bound::positive,
     .default_value = Value{1e-3}, .default_doc = "0.001", .unit = "rad",
     .description = "Thresholds in the rates (theta_max, the collision matrix's angles) are rounded over "
                    "this width, so that Newton does not chatter at a kink (physics.md §3 case 12).",
     .apply = [](Scene& s, const Value& v) { s.pde.kink_width = num(v); },
     .show = [](const Scene& s) { return show_double(s.pde.kink_width); }},
    {.table = "continuum", .name = "t_max", .type = Type::floating, .bound = Bound::positive,
     .default_value = Value{1e8}, .default_doc = "1e8", .unit = "update steps",
     .description = "Give up (steady = false) after this time.",
     .apply = [](Scene& s, const Value& v) { s.pde.t_max = num(v); },
     .show = [](const Scene& s) { return show_double(s.pde.t_max); }},
    {.table = "continuum", .name = "max_steps", .type = Type::integer, .bound = Bound::int_range,
     .default_value = Value{std::int64_t{1000000}}, .default_doc = "1000000", .unit = "time steps",
     .min_int = 0, .max_int = 1000000000,
     .description = "Give up (no steady state, with a message giving the budget) after this many integrator "
                    "steps in one run, so that a run that oscillates instead of settling ends; 0: no budget.",
     .apply = [](Scene& s, const Value& v) { s.pde.max_steps = static_cast<long>(std::get<std::int64_t>(v)); },
     .show = [](const Scene& s) { return std::to_string(s.pde.max_steps); }},
    {.table = "continuum", .name = "steady_tol", .type = Type::floating, .bound = Bound::positive,
     .default_value = Value{1e-9}, .default_doc = "1e-9",
     .description = "Steady when max |dh/dt - Q/L| and max |dR/dt| are below steady_tol Q/L.",
     .apply = [](Scene& s, const Value& v) { s.pde.steady_tol = num(v); },
     .show = [](const Scene& s) { return show_double(s.pde.steady_tol); }},
    {.table = "continuum", .name = "sample_interval", .type = Type::floating, .bound = Bound::flux,
     .default_value = Value{0.0}, .default_doc = "0 (L/v0)", .unit = "update steps",
     .description = "Spacing of the samples of the approach to the steady state while the pile forms "
                    "(later at least 5% of the time).",
     .apply = [](Scene& s, const Value& v) { s.pde.sample_interval = num(v); },
     .show = [](const Scene& s) { return show_double(s.pde.sample_interval); }},
  }});
  // clang-format on
  for (auto& table : t)
    for (auto& k : table.keys)
      if (k.type == Type::angle) k.deg_name = fmt::format("{}_deg", k.name);
  return t;
}

std::string quoted_choices(const KeySpec& spec) {
  std::string out;
  for (auto c : spec.choices) out += fmt::format("{}\"{}\"", out.empty() ? "" : ", ", c);
  return out;
}

std::string expected_type(const KeySpec& spec, bool degrees) {
  switch (spec.type) {
    case Type::floating:
      return "a float";
    case Type::integer:
      return "an integer";
    case Type::string:
      return "a string";
    case Type::choice:
      return "a string, one of: " + quoted_choices(spec);
    case Type::angle:
      return degrees ? "a float, in degrees" : "a float, in radians";
  }
  return "a value";
}

ValueProblem wrong_type(const KeySpec& spec, bool degrees, const toml::node& node) {
  return {"wrong type, got " + describe(node), expected_type(spec, degrees)};
}

// Range test and message for a finite number; empty when the value is accepted.
std::optional<ValueProblem> check_range(const KeySpec& spec, bool degrees, double x) {
  const std::string shown = format_double(x);
  const std::string range = range_text(spec, degrees);
  switch (spec.bound) {
    case Bound::any:
      return std::nullopt;
    case Bound::positive:
      if (x > 0) return std::nullopt;
      return ValueProblem{shown + " is out of range", range};
    case Bound::flux:
    case Bound::positive_flux:
      if (x < 0) return ValueProblem{shown + " is a negative flux", range + ", in " + std::string(spec.unit)};
      if (x > 0 || spec.bound == Bound::flux) return std::nullopt;
      return ValueProblem{shown + " is out of range", range};
    case Bound::probability:
      if (x >= 0 && x <= 1) return std::nullopt;
      return ValueProblem{shown + " is not a probability", range};
    case Bound::angle: {
      const double half_turn = degrees ? 90.0 : std::numbers::pi / 2;
      if (x > -half_turn && x < half_turn) return std::nullopt;
      return ValueProblem{shown + " is out of range", range};
    }
    case Bound::count:
      if (x >= 2 && x <= 10'000'000) return std::nullopt;
      return ValueProblem{shown + " is out of range", range};
    case Bound::int_range:
      if (x >= static_cast<double>(spec.min_int) && x <= static_cast<double>(spec.max_int))
        return std::nullopt;
      return ValueProblem{shown + " is out of range", range};
  }
  return std::nullopt;
}

}  // namespace

std::string describe(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return fmt::format("a string \"{}\"", printable(*node.value<std::string>()));
    case toml::node_type::integer:
      return fmt::format("an integer ({})", *node.value<std::int64_t>());
    case toml::node_type::floating_point:
      return fmt::format("a float ({})", format_double(*node.value<double>()));
    case toml::node_type::boolean:
      return fmt::format("a boolean ({})", *node.value<bool>());
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

double degrees_to_radians(double degrees) {
  // (deg * pi) / 180, in this order: 57 degrees then gives 0.99483767363676778, the documented default.
  return degrees * std::numbers::pi / 180.0;
}

std::string KeySpec::dotted() const { return fmt::format("{}.{}", table, name); }

const std::vector<TableSpec>& tables() {
  static const std::vector<TableSpec> all = build_tables();
  return all;
}

const TableSpec* find_table(std::string_view name) {
  for (const auto& t : tables())
    if (t.name == name) return &t;
  return nullptr;
}

std::optional<KeyMatch> find_key(const TableSpec& table, std::string_view written_name) {
  for (const auto& k : table.keys) {
    if (k.name == written_name) return KeyMatch{&k, false};
    if (!k.deg_name.empty() && k.deg_name == written_name) return KeyMatch{&k, true};
  }
  return std::nullopt;
}

std::vector<std::string_view> accepted_names(const TableSpec& table) {
  std::vector<std::string_view> names;
  for (const auto& k : table.keys) {
    names.push_back(k.name);
    if (!k.deg_name.empty()) names.push_back(k.deg_name);
  }
  return names;
}

std::string range_text(const KeySpec& spec, bool degrees) {
  const std::string n = degrees ? spec.deg_name : std::string(spec.name);
  switch (spec.bound) {
    case Bound::any:
      return "any finite value";
    case Bound::positive:
    case Bound::positive_flux:
      return n + " > 0";
    case Bound::flux:
      return n + " >= 0";
    case Bound::probability:
      return fmt::format("a probability, 0 <= {} <= 1", n);
    case Bound::angle:
      return degrees ? fmt::format("-90 < {} < 90", n) : fmt::format("-pi/2 < {} < pi/2", n);
    case Bound::count:
      return fmt::format("2 <= {} <= 10000000", n);
    case Bound::int_range:
      return fmt::format("{} <= {} <= {}", spec.min_int, n, spec.max_int);
  }
  return "";
}

namespace {

// A string goes into one line of every output header, and scene.name also names the default output
// directory out/<name>: a newline, tab or NUL would break the header (issue 17 item 10), a '/' or ".."
// would put the outputs elsewhere.
std::optional<ValueProblem> text_problem(const KeySpec& spec, const std::string& text) {
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      return ValueProblem{fmt::format("contains the control character U+{:04X}", u),
                          "one line of printable text, without newline, tab or NUL"};
  }
  if (spec.table == "scene" && spec.name == "name" &&
      (text.find('/') != std::string::npos || text == "." || text == ".."))
    return ValueProblem{fmt::format("'{}' cannot name a directory", text),
                        "a name without '/', other than . and .., since it names the default output "
                        "directory out/<name>"};
  return std::nullopt;
}

}  // namespace

std::variant<Value, ValueProblem> check_value(const KeySpec& spec, bool degrees, const toml::node& node) {
  switch (spec.type) {
    case Type::string:
      if (auto s = node.value_exact<std::string>()) {
        if (auto p = text_problem(spec, *s)) return *p;
        return Value{*s};
      }
      return wrong_type(spec, degrees, node);
    case Type::choice: {
      auto s = node.value_exact<std::string>();
      if (!s) return wrong_type(spec, degrees, node);
      for (auto c : spec.choices)
        if (c == *s) return Value{*s};
      ValueProblem p{fmt::format("'{}' is not a valid {}", printable(*s), spec.name),
                     "one of: " + quoted_choices(spec)};
      if (auto near = nearest_name(*s, spec.choices))
        p.expected += fmt::format("; did you mean \"{}\"?", *near);
      return p;
    }
    case Type::integer: {
      if (!node.is_integer()) return wrong_type(spec, degrees, node);
      const std::int64_t n = *node.value_exact<std::int64_t>();
      // Compared as integers: 2^53 + 1 rounds to 2^53 as a double and would pass (issue 17 item 13).
      const bool outside_ints = spec.bound == Bound::int_range && (n < spec.min_int || n > spec.max_int);
      if (auto p = check_range(spec, degrees, static_cast<double>(n)); p || outside_ints) {
        if (!p) p = ValueProblem{"", range_text(spec, degrees)};
        p->message = fmt::format("{} is out of range", n);  // the exact integer, not its double
        return *p;
      }
      return Value{n};
    }
    case Type::floating:
    case Type::angle: {
      if (!node.is_number()) return wrong_type(spec, degrees, node);
      // An integer is accepted as a float: "L = 200" means 200.0.
      const double x = node.is_integer() ? static_cast<double>(*node.value_exact<std::int64_t>())
                                         : *node.value_exact<double>();
      if (!std::isfinite(x)) {
        std::string expected = "a finite float";
        if (spec.bound != Bound::any) expected += ", " + range_text(spec, degrees);
        return ValueProblem{format_double(x) + " is not a finite number", expected};
      }
      if (auto p = check_range(spec, degrees, x)) return *p;
      return Value{degrees ? degrees_to_radians(x) : x};
    }
  }
  return wrong_type(spec, degrees, node);
}

}  // namespace silofill::scene::schema
