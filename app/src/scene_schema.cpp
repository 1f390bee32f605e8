// The scene schema: every table and key with its type, unit, default and accepted range, and the
// value checks that apply them. Order here is the order of docs/scenes.md and of resolved_parameters.
#include "scene_schema.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace silofill::app::schema {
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
    {.table = "silo", .name = "Q", .type = Type::floating, .bound = Bound::flux,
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
               "Parameters of the granular-media lattice gas. They are validated and recorded now; the "
               "lattice engine (a later issue) consumes them.", {
    {.table = "lattice", .name = "epsilon", .type = Type::floating, .bound = Bound::probability,
     .default_value = Value{0.25}, .default_doc = "0.25",
     .description = "Restitution: probability that a collision conserves energy.",
     .apply = [](Scene& s, const Value& v) { s.lattice.epsilon = num(v); },
     .show = [](const Scene& s) { return show_double(s.lattice.epsilon); }},
    {.table = "lattice", .name = "mu", .type = Type::floating, .bound = Bound::probability,
     .default_value = Value{0.25}, .default_doc = "0.25",
     .description = "Friction: probability that a mover arriving at a bulk node stops.",
     .apply = [](Scene& s, const Value& v) { s.lattice.mu = num(v); },
     .show = [](const Scene& s) { return show_double(s.lattice.mu); }},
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
  }
  return "";
}

std::variant<Value, ValueProblem> check_value(const KeySpec& spec, bool degrees, const toml::node& node) {
  switch (spec.type) {
    case Type::string:
      if (auto s = node.value_exact<std::string>()) return Value{*s};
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
      if (auto p = check_range(spec, degrees, static_cast<double>(n))) {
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

}  // namespace silofill::app::schema
