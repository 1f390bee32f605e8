// Internal: the scene schema. One description of every table and key drives the loader's checks, the
// resolved parameter list and the generated reference (docs/scenes.md), so the three cannot disagree.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "silofill/scene/scene.hpp"

namespace silofill::scene::schema {

enum class Type {
  floating,  // integers are accepted too: "L = 200" should not be an error
  integer,
  string,
  choice,  // a string from a fixed list
  angle,   // a float in radians as `key`, or in degrees as `key_deg`
};

// The accepted values of a numeric key; also selects the wording of the out-of-range message.
enum class Bound {
  any,            // any finite value
  positive,       // > 0
  flux,           // >= 0, a particle flux
  positive_flux,  // > 0, a particle flux
  probability,    // in [0, 1]
  angle,          // in (-pi/2, pi/2), open
  count,          // integer in [2, 10000000]
  int_range,      // integer in [KeySpec::min_int, KeySpec::max_int]
};

enum class Need {
  optional,
  required,
  required_without_mixture,  // silo.Q: a mixture's Q_up + Q_dn stand in for it
  required_for_thick_flow,   // theory.theta_n; enforced by continuum::check_theory_params
};

using Value = std::variant<double, std::int64_t, std::string>;

struct KeySpec {
  std::string_view table{};
  std::string_view name{};  // the radian name for an angle; the degree name adds "_deg"
  Type type{};
  Bound bound = Bound::any;
  Need need = Need::optional;
  std::optional<Value> default_value{};  // empty: required, or derived (scene.name, silo.Q, mixture.r)
  // The default under lattice.rules = "old-model" (the first calibration), where it differs from
  // default_value, the default of the runners rules (docs/calibration.md, "The defaults").
  std::optional<Value> old_model{};
  std::string_view default_doc{};
  std::string_view unit{};
  std::vector<std::string_view> choices{};  // Type::choice only
  std::string_view cross_rule{};            // a documented constraint involving other keys
  std::int64_t min_int = 0, max_int = 0;    // Bound::int_range only
  std::string_view description{};
  void (*apply)(Scene&, const Value&){};  // store a checked value into the scene
  std::string (*show)(const Scene&){};    // the resolved value as written into output headers

  std::string deg_name{};  // "theta_rep_deg" for an angle, empty otherwise; filled in by tables()

  std::string dotted() const;
};

struct TableSpec {
  std::string_view name;
  bool optional_table = false;  // [mixture]: its presence is what makes a scene a mixture
  std::string_view description;
  std::vector<KeySpec> keys;
};

const std::vector<TableSpec>& tables();
const TableSpec* find_table(std::string_view name);

struct KeyMatch {
  const KeySpec* spec;
  bool degrees;  // written as key_deg
};
std::optional<KeyMatch> find_key(const TableSpec& table, std::string_view written_name);

// Every name a user may write in a table, radian and degree forms alike, in schema order.
std::vector<std::string_view> accepted_names(const TableSpec& table);

struct ValueProblem {
  std::string message;
  std::string expected;
};

// Type, finiteness, range and choice checks of one value; angles come back in radians.
std::variant<Value, ValueProblem> check_value(const KeySpec& spec, bool degrees, const toml::node& node);

// "a string \"abc\"", "an integer (3)", "a table": what the user gave, for "wrong type" messages.
std::string describe(const toml::node& node);

// "-pi/2 < theta_rep < pi/2", "L > 0", ...: the accepted range in the unit the user wrote.
std::string range_text(const KeySpec& spec, bool degrees);

double degrees_to_radians(double degrees);

// Wording helpers, shared by the loader and the override parser (defined in diagnostic.cpp).
std::string format_double(double x);                                 // shortest text that reads back as x
std::string join_names(const std::vector<std::string_view>& names);  // "a, b, c"
// Text from the user made safe to echo: control bytes escaped, long text shortened.
std::string printable(std::string_view text);
// The candidate a user most likely meant, if one is close enough to be a plausible typo.
std::optional<std::string_view> nearest_name(std::string_view word,
                                             const std::vector<std::string_view>& candidates);
// "unknown key 'Lx'" plus "(expected one of: L, Q; did you mean 'L'?)"
ValueProblem unknown_name(std::string_view what, std::string_view word,
                          const std::vector<std::string_view>& candidates);

}  // namespace silofill::scene::schema
