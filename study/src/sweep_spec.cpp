#include "sweep_spec.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "silofill/compare/bounded_read.hpp"

namespace silofill::study {

using scene::Diagnostic;

namespace {

namespace fs = std::filesystem;

class Reader {
 public:
  Reader(fs::path file, std::vector<Diagnostic>& problems) : file_(std::move(file)), problems_(problems) {}

  void report(const toml::node* at, std::string key, std::string message, std::string expected) {
    int line = 1, column = 1;
    if (at && at->source().begin.line > 0) {
      line = static_cast<int>(at->source().begin.line);
      column = static_cast<int>(at->source().begin.column);
    }
    problems_.push_back(
        {file_.string(), line, column, std::move(key), std::move(message), std::move(expected)});
  }
  static int line_of(const toml::node* n) {
    return n && n->source().begin.line > 0 ? static_cast<int>(n->source().begin.line) : 1;
  }

 private:
  fs::path file_;
  std::vector<Diagnostic>& problems_;
};

// A value as it would be written after "key=" in --set: numbers in their shortest exact form, strings bare.
std::optional<std::string> override_text(const toml::node& v, double& number) {
  number = std::numeric_limits<double>::quiet_NaN();
  if (const auto* i = v.as_integer()) {
    number = static_cast<double>(i->get());
    return fmt::format("{}", i->get());
  }
  if (const auto* f = v.as_floating_point()) {
    number = f->get();
    if (!std::isfinite(number)) return std::nullopt;
    return fmt::format("{}", f->get());
  }
  if (const auto* s = v.as_string()) return s->get();
  return std::nullopt;
}

// The [sweep] table's keys into spec; against_node: where sweep.against was given.
void read_sweep_table(Reader& r, const toml::table& s, const fs::path& file, SweepSpec& spec,
                      const toml::node*& against_node) {
  for (const auto& [k, node] : s) {
    const std::string key = "sweep." + std::string(k.str());
    if (k == "name" || k == "description" || k == "scene") {
      const auto* v = node.as_string();
      if (!v) {
        r.report(&node, key, "not a string", "a quoted string");
        continue;
      }
      if (k == "name") spec.name = v->get();
      if (k == "description") spec.description = v->get();
      if (k == "scene") {
        spec.scene = file.parent_path() / v->get();
        std::error_code ec;
        if (!fs::is_regular_file(*spec.scene, ec))
          r.report(&node, key, fmt::format("no scene file {}", spec.scene->string()),
                   "a scene file's path relative to the sweep file");
      }
    } else if (k == "set") {
      const auto* a = node.as_array();
      if (!a) {
        r.report(&node, key, "not an array", "an array of \"table.key=value\" strings");
        continue;
      }
      for (const auto& e : *a) {
        if (const auto* v = e.as_string()) {
          spec.set.push_back(v->get());
          spec.set_lines.push_back(Reader::line_of(&e));
        } else {
          r.report(&e, key, "not a string", "\"table.key=value\"");
        }
      }
    } else if (k == "bootstrap") {
      const auto* v = node.as_integer();
      if (!v || v->get() < 0 || v->get() == 1 || v->get() > 100000)
        r.report(&node, key, "not a resample count", "0 (none) or an integer from 2 to 100000");
      else
        spec.bootstrap = static_cast<int>(v->get());
    } else if (k == "against") {
      const auto* v = node.as_string();
      if (!v)
        r.report(&node, key, "not a string", "an axis key, \"psi\" or \"q_ratio\"");
      else {
        spec.against = v->get();
        against_node = &node;
      }
    } else {
      r.report(&node, key, "unknown key", "name, description, scene, set, bootstrap, against");
    }
  }
}

// An axis's values: one scalar per point, or with linked keys an array of one scalar per key.
void read_axis_values(Reader& r, const toml::array& values, SweepAxis& axis) {
  std::set<std::vector<std::string>> seen;
  const std::size_t n = axis.keys.size();
  for (const auto& v : values) {
    // One key: a scalar per point; linked keys: an array of one scalar per key.
    std::vector<const toml::node*> parts;
    if (n == 1) {
      parts.push_back(&v);
    } else if (const auto* arr = v.as_array(); arr && arr->size() == n) {
      for (const auto& e : *arr) parts.push_back(&e);
    } else {
      r.report(&v, "axis.values", fmt::format("not an array of {} values", n), "one value per key");
      continue;
    }
    std::vector<std::string> texts;
    double first_number = 0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      double number = 0;
      const std::optional<std::string> text = override_text(*parts[i], number);
      if (!text) {
        r.report(parts[i], "axis.values", "not a finite number or a string", "numbers or strings");
        break;
      }
      texts.push_back(*text);
      if (i == 0) first_number = number;
    }
    if (texts.size() != n) continue;
    if (!seen.insert(texts).second) r.report(&v, "axis.values", "a value given twice", "distinct values");
    axis.values.push_back(texts);
    axis.numbers.push_back(first_number);
  }
}

// One [[axis]] table; nothing (with the problem reported) when its keys or values are missing. keys: the
// keys of the axes before it, each to be swept once.
std::optional<SweepAxis> read_axis(Reader& r, const toml::node& a, std::set<std::string>& keys) {
  const toml::table* t = a.as_table();
  if (!t) {
    r.report(&a, "axis", "not a table", "[[axis]] tables");
    return std::nullopt;
  }
  SweepAxis axis;
  axis.line = Reader::line_of(&a);
  for (const auto& [k, node] : *t)
    if (k != "key" && k != "values")
      r.report(&node, "axis." + std::string(k.str()), "unknown key", "key, values");
  const toml::node* key_node = t->get("key");
  if (const auto* one = key_node ? key_node->as_string() : nullptr) {
    axis.keys.push_back(one->get());
  } else if (const auto* many = key_node ? key_node->as_array() : nullptr) {
    for (const auto& k : *many)
      if (const auto* v = k.as_string()) axis.keys.push_back(v->get());
    if (axis.keys.size() != many->size() || axis.keys.empty()) axis.keys.clear();
  }
  const bool keys_ok = !axis.keys.empty() &&
                       std::all_of(axis.keys.begin(), axis.keys.end(),
                                   [](const std::string& k) { return k.find('.') != std::string::npos; });
  if (!keys_ok) {
    r.report(key_node ? key_node : &a, "axis.key", "missing or not table.key names",
             "a scene key as for --set, e.g. \"lattice.mu_dn\", or an array of them");
    return std::nullopt;
  }
  axis.line = Reader::line_of(key_node);
  for (const std::string& k : axis.keys)
    if (!keys.insert(k).second) r.report(key_node, "axis.key", k + " swept twice", "each key on one axis");
  const auto* values = t->get_as<toml::array>("values");
  if (!values || values->empty()) {
    r.report(values ? static_cast<const toml::node*>(values) : &a, "axis.values", "missing or empty",
             "a non-empty array of numbers or strings");
    return std::nullopt;
  }
  read_axis_values(r, *values, axis);
  return axis;
}

void read_axes(Reader& r, const toml::table& root, SweepSpec& spec) {
  const toml::array* axes = root["axis"].as_array();
  if (!axes || axes->empty()) {
    r.report(root.get("axis"), "axis", "no axis", "at least one [[axis]] table with key and values");
    return;
  }
  std::set<std::string> keys;
  for (const auto& a : *axes)
    if (std::optional<SweepAxis> axis = read_axis(r, a, keys)) spec.axes.push_back(std::move(*axis));
  double points = 1;
  for (const SweepAxis& axis : spec.axes) points *= static_cast<double>(axis.values.size());
  if (points > 100000) r.report(axes, "axis", fmt::format("{:.0f} points", points), "at most 100000 points");
}

// sweep.against: the first axis's key when not given, else an axis key or a derived variable.
void check_against(Reader& r, SweepSpec& spec, const toml::node* against_node) {
  if (spec.against.empty()) {
    if (!spec.axes.empty()) spec.against = spec.axes.front().key();
  } else {
    std::vector<std::string> allowed = derived_sweep_variables();
    for (const SweepAxis& axis : spec.axes) allowed.insert(allowed.end(), axis.keys.begin(), axis.keys.end());
    if (std::find(allowed.begin(), allowed.end(), spec.against) == allowed.end())
      r.report(against_node, "sweep.against",
               fmt::format("'{}' is neither an axis key nor derived", spec.against),
               fmt::format("one of {}", fmt::join(allowed, ", ")));
  }
}

// The sweep file as a TOML table; nothing, with the problem, when it cannot be read or parsed.
std::optional<toml::table> parse_sweep_file(const fs::path& file, std::vector<Diagnostic>& problems) {
  std::string content;
  try {
    content = compare::read_file_bounded(file, compare::kMaxTextInputBytes, "sweep file");
  } catch (const compare::InputError& e) {
    problems.push_back({file.string(), 1, 1, "", e.reason() + ": the sweep file", "a readable TOML file"});
    return std::nullopt;
  }
  try {
    return toml::parse(content, file.string());
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    problems.push_back({file.string(), std::max(1, static_cast<int>(b.line)),
                        std::max(1, static_cast<int>(b.column)), "",
                        fmt::format("syntax error: {}", e.description()), ""});
    return std::nullopt;
  }
}

}  // namespace

std::optional<SweepSpec> load_sweep(const fs::path& file, std::vector<Diagnostic>& problems) {
  const std::size_t before = problems.size();
  Reader r(file, problems);
  const std::optional<toml::table> root = parse_sweep_file(file, problems);
  if (!root) return std::nullopt;
  SweepSpec spec;
  spec.file = file;
  spec.name = file.stem().string();
  for (const auto& [k, node] : *root)
    if (k.str() != "sweep" && k.str() != "axis")
      r.report(&node, std::string(k.str()), "unknown table", "[sweep] and [[axis]] tables");
  const toml::node* against_node = nullptr;
  if (const toml::table* s = (*root)["sweep"].as_table())
    read_sweep_table(r, *s, file, spec, against_node);
  else if (root->contains("sweep"))
    r.report(root->get("sweep"), "sweep", "not a table", "a [sweep] table");
  read_axes(r, *root, spec);
  check_against(r, spec, against_node);
  if (problems.size() > before) return std::nullopt;
  return spec;
}

std::vector<SweepPoint> sweep_points(const SweepSpec& spec) {
  std::vector<SweepPoint> points;
  std::vector<int> at(spec.axes.size(), 0);
  for (int index = 0;; ++index) {
    SweepPoint p;
    p.index = index;
    p.at = at;
    // An axis key replaces the same key of the sweep's `set` (the loader takes one --set per key).
    const auto on_an_axis = [&](const std::string& o) {
      const std::string key = o.substr(0, o.find('='));
      return std::any_of(spec.axes.begin(), spec.axes.end(), [&](const SweepAxis& axis) {
        return std::find(axis.keys.begin(), axis.keys.end(), key) != axis.keys.end();
      });
    };
    for (std::size_t k = 0; k < spec.set.size(); ++k) {
      if (on_an_axis(spec.set[k])) continue;
      p.overrides.push_back(spec.set[k]);
      p.override_lines.push_back(k < spec.set_lines.size() ? spec.set_lines[k] : 1);
    }
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      const SweepAxis& axis = spec.axes[a];
      const auto i = static_cast<std::size_t>(at[a]);
      for (std::size_t k = 0; k < axis.keys.size(); ++k) {
        p.overrides.push_back(axis.keys[k] + "=" + axis.values[i][k]);
        p.override_lines.push_back(axis.line);
      }
      p.label += fmt::format("{}{}", a ? ", " : "", axis.label(i));
    }
    points.push_back(std::move(p));
    std::size_t a = spec.axes.size();
    while (a > 0 && ++at[a - 1] == static_cast<int>(spec.axes[a - 1].values.size())) at[--a] = 0;
    if (a == 0) break;
  }
  return points;
}

int SweepPoint::line_of_override(int override_index) const {
  const auto k = static_cast<std::size_t>(override_index - 1);  // 1-based, as the loader counts --set
  return k < override_lines.size() ? override_lines[k] : 1;
}

std::string SweepAxis::label(std::size_t i) const {
  std::string s;
  for (std::size_t k = 0; k < keys.size(); ++k)
    s += fmt::format("{}{}={}", k ? ", " : "", keys[k], values[i][k]);
  return s;
}

}  // namespace silofill::study
