// Loading a scene: parse the TOML, merge the --set overrides, check every key against the schema,
// fill in defaults, run the cross-parameter checks, and turn every failure into a Diagnostic.
// Nothing here throws to the caller: an exception would hide every problem but the first.
#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <tuple>

#include "key_use.hpp"
#include "schema.hpp"
#include "silofill/compare/bounded_read.hpp"
#include "silofill/scene/overrides.hpp"
#include "silofill/scene/scene.hpp"

namespace silofill::scene {
namespace {

using schema::KeySpec;
using schema::TableSpec;

constexpr std::string_view kBuiltinSource = "<built-in default>";

struct Pos {
  std::string file;
  int line = 1;
  int column = 1;
};

// One key as written, in the file or in an override.
struct Entry {
  bool degrees = false;
  std::string written;  // dotted, as the user wrote it: "theory.theta_rep_deg"
  const toml::node* node = nullptr;
  Pos key_pos, value_pos;
  bool from_override = false;
};

class Loader {
 public:
  explicit Loader(std::string label) : label_(std::move(label)) {}

  LoadResult run(std::string_view text, std::string source, std::string stem,
                 const std::vector<std::string>& overrides);

 private:
  Pos at(const toml::source_region& r) const {
    // Nodes made programmatically have no position; 1:1 still points into the right file.
    if (r.begin.line == 0) return {label_, 1, 1};
    return {label_, static_cast<int>(r.begin.line), static_cast<int>(r.begin.column)};
  }
  void report(const Pos& p, std::string key, std::string message, std::string expected) {
    problems_.push_back({p.file, p.line, p.column, std::move(key), std::move(message), std::move(expected)});
  }
  void walk_file(const toml::table& root);
  void add_override(const Override& o);
  void add(const TableSpec& table, std::string_view name, Entry e);
  void check_values();
  void check_required();
  Scene build(std::string source, std::string stem) const;
  std::string rules_value() const;
  void check_cross(const Scene& scene);
  void check_unused(const Scene& scene);
  Pos table_pos(std::string_view table) const {
    auto it = table_pos_.find(std::string(table));
    return it != table_pos_.end() ? it->second : Pos{label_, 1, 1};
  }

  std::string label_;
  std::vector<Diagnostic> problems_;
  std::map<const KeySpec*, Entry> entries_;
  std::map<const KeySpec*, schema::Value> values_;  // checked values, radians for angles
  std::set<std::string> failed_;                    // dotted keys whose own check failed
  std::map<std::string, Pos> table_pos_;            // tables present, at their header
};

void Loader::walk_file(const toml::table& root) {
  std::vector<std::string_view> table_names;
  for (const auto& t : schema::tables()) table_names.push_back(t.name);
  for (auto&& [k, v] : root) {
    const std::string_view name = k.str();
    const TableSpec* table = schema::find_table(name);
    if (!table) {
      if (v.is_table()) {
        auto p = schema::unknown_name("table", name, table_names);
        report(at(v.source()), std::string(schema::printable(name)), p.message, p.expected);
        continue;
      }
      // A key before any [table] header: say which table it belongs to, if any.
      std::string expected = fmt::format("keys inside a table: {}", schema::join_names(table_names));
      for (const auto& t : schema::tables())
        if (schema::find_key(t, name)) expected += fmt::format("; did you mean {} under [{}]?", name, t.name);
      report(at(k.source()), schema::printable(name),
             fmt::format("key '{}' outside any table", schema::printable(name)), expected);
      continue;
    }
    const auto* tab = v.as_table();
    if (!tab) {
      report(at(v.source()), std::string(name), "wrong type, got " + schema::describe(v),
             fmt::format("a table [{}]", name));
      continue;
    }
    table_pos_.emplace(std::string(name), at(v.source()));
    for (auto&& [kk, vv] : *tab) {
      Entry e;
      e.node = &vv;
      e.key_pos = at(kk.source());
      e.value_pos = at(vv.source());
      add(*table, kk.str(), std::move(e));
    }
  }
}

void Loader::add_override(const Override& o) {
  const Pos key_pos{"--set", o.index, 1};
  const TableSpec* table = schema::find_table(o.table);
  if (!table) {
    std::vector<std::string_view> names;
    for (const auto& t : schema::tables()) names.push_back(t.name);
    auto p = schema::unknown_name("table", o.table, names);
    report(key_pos, schema::printable(o.table + "." + o.name), p.message, p.expected);
    return;
  }
  // An override may create a table, e.g. [mixture]; its problems of missing keys then point here.
  table_pos_.emplace(o.table, key_pos);
  Entry e;
  e.node = &o.value();
  e.key_pos = key_pos;
  e.value_pos = {"--set", o.index, o.value_column};
  e.from_override = true;
  add(*table, o.name, std::move(e));
}

void Loader::add(const TableSpec& table, std::string_view name, Entry e) {
  const std::string dotted = fmt::format("{}.{}", table.name, schema::printable(name));
  auto match = schema::find_key(table, name);
  if (!match) {
    auto p = schema::unknown_name("key", name, schema::accepted_names(table));
    // After [silo], "lattice = ..." is silo.lattice: most likely a [lattice] header was forgotten.
    if (schema::find_table(name)) p.expected += fmt::format("; did you mean a [{}] table?", name);
    report(e.key_pos, dotted, p.message, p.expected);
    return;
  }
  e.degrees = match->degrees;
  e.written = dotted;
  const KeySpec* spec = match->spec;
  auto it = entries_.find(spec);
  if (it != entries_.end()) {
    const Entry& first = it->second;
    // An override replaces the file's value in either unit; within the file (or within the overrides)
    // radians and degrees together are ambiguous.
    if (first.from_override == e.from_override && first.degrees != e.degrees) {
      report(e.key_pos, dotted, fmt::format("given twice, as {} and {}", spec->name, spec->deg_name),
             fmt::format("only one of {} (radians) and {} (degrees)", spec->name, spec->deg_name));
      failed_.insert(spec->dotted());
      return;
    }
    // Two --set of one key: the last would win silently, even over an invalid first (issue 17 item 15).
    if (first.from_override && e.from_override) {
      report(e.key_pos, dotted,
             fmt::format("given twice on the command line (--set {} and --set {})", first.key_pos.line,
                         e.key_pos.line),
             "each key in one --set only");
      failed_.insert(spec->dotted());
      return;
    }
  }
  entries_.insert_or_assign(spec, std::move(e));
}

void Loader::check_values() {
  for (const auto& t : schema::tables()) {
    for (const auto& spec : t.keys) {
      auto it = entries_.find(&spec);
      if (it == entries_.end() || failed_.count(spec.dotted())) continue;
      const Entry& e = it->second;
      auto checked = schema::check_value(spec, e.degrees, *e.node);
      if (auto* v = std::get_if<schema::Value>(&checked)) {
        values_.emplace(&spec, std::move(*v));
        continue;
      }
      auto& p = std::get<schema::ValueProblem>(checked);
      // `--set scene.name=2024` reads a number; say how to pass it as a string.
      if (e.from_override && !e.node->is_string() && spec.type == schema::Type::string)
        p.expected += fmt::format(", quoted: --set '{}=\"...\"'", e.written);
      report(e.value_pos, e.written, p.message, p.expected);
      failed_.insert(spec.dotted());
    }
  }
}

void Loader::check_required() {
  const bool mixture = table_pos_.count("mixture") > 0;
  for (const auto& t : schema::tables()) {
    if (t.optional_table && !table_pos_.count(std::string(t.name))) continue;
    for (const auto& spec : t.keys) {
      const bool needed = spec.need == schema::Need::required ||
                          (spec.need == schema::Need::required_without_mixture && !mixture);
      if (!needed || entries_.count(&spec) || failed_.count(spec.dotted())) continue;
      std::string expected = schema::range_text(spec, false);
      if (!spec.deg_name.empty()) expected = fmt::format("{} or {}, {}", spec.name, spec.deg_name, expected);
      if (!spec.unit.empty() && spec.type != schema::Type::angle)
        expected += fmt::format(", in {}", spec.unit);
      if (spec.need == schema::Need::required_without_mixture) expected += ", or a [mixture] table";
      report(table_pos(t.name), spec.dotted(),
             fmt::format("missing required key '{}' in [{}]", spec.name, t.name), expected);
      failed_.insert(spec.dotted());
    }
  }
}

// lattice.rules as given (checked), or empty: the rule set whose defaults the keys not given take.
std::string Loader::rules_value() const {
  for (const auto& [spec, value] : values_)
    if (spec->dotted() == "lattice.rules") return std::get<std::string>(value);
  return {};
}

Scene Loader::build(std::string source, std::string stem) const {
  Scene s;
  s.name = std::move(stem);
  s.source = std::move(source);
  const bool mixture = table_pos_.count("mixture") > 0;
  if (mixture) s.theory.mixture.emplace();
  const bool old_model = rules_value() == "old-model";
  const KeySpec* q_spec = nullptr;
  for (const auto& t : schema::tables()) {
    if (t.optional_table && !mixture) continue;
    for (const auto& spec : t.keys) {
      if (spec.dotted() == "silo.Q") q_spec = &spec;
      // A failed key falls back to its default, so that later checks see a plausible value.
      if (auto it = values_.find(&spec); it != values_.end())
        spec.apply(s, it->second);
      else if (old_model && spec.old_model)
        spec.apply(s, *spec.old_model);
      else if (spec.default_value)
        spec.apply(s, *spec.default_value);
    }
  }
  if (mixture && q_spec && !entries_.count(q_spec))
    s.theory.Q = s.theory.mixture->Q_up + s.theory.mixture->Q_dn;
  for (const auto& [spec, e] : entries_)
    s.given_at[spec->dotted()] = {e.key_pos.file, e.key_pos.line, e.key_pos.column};
  for (const auto& [table, pos] : table_pos_) s.tables_given.insert(table);
  return s;
}

// The keys each cross-parameter check reads (by the key it reports at). If one of them failed its own
// check, the cross check would judge a default the user never wrote, so it is skipped.
std::vector<std::string_view> inputs_of(std::string_view key) {
  if (key == "theory.theta_n") return {"theory.flow", "theory.theta_n"};
  if (key == "theory.lambda") return {"theory.lambda", "theory.flow"};
  if (key == "theory.x_min")
    return {"theory.x_min",  "silo.L",         "theory.theta_rep", "theory.v0",  "theory.gamma",
            "theory.lambda", "theory.rt_form", "theory.slope",     "theory.flow"};
  if (key == "mixture.theta_up") return {"mixture.theta_up", "mixture.theta_dn"};
  if (key == "silo.Q") return {"silo.Q", "mixture.Q_up", "mixture.Q_dn"};
  return {};
}

void Loader::check_cross(const Scene& scene) {
  for (auto& p : continuum::check_theory_params(scene.theory)) {
    const auto inputs = inputs_of(p.key);
    const bool skip = inputs.empty() ? !failed_.empty()
                                     : std::any_of(inputs.begin(), inputs.end(), [&](std::string_view k) {
                                         return failed_.count(std::string(k)) > 0;
                                       });
    if (skip) continue;
    const auto dot = p.key.find('.');
    const std::string table = p.key.substr(0, dot);
    Pos pos = table_pos(table);
    std::string key = p.key;
    if (const auto* t = schema::find_table(table)) {
      if (auto m = schema::find_key(*t, p.key.substr(dot + 1))) {
        if (auto it = entries_.find(m->spec); it != entries_.end()) {
          pos = it->second.key_pos;
          key = it->second.written;
        }
      }
    }
    report(pos, key, p.message, p.expected);
  }
}

// A key the scene gives but does not use would be ignored without a word (issue 17 item 14).
void Loader::check_unused(const Scene& scene) {
  for (const auto& [spec, e] : entries_) {
    if (failed_.count(spec->dotted())) continue;
    if (const auto why = unused_key_reason(spec->dotted(), scene))
      report(e.key_pos, e.written, "unused by this scene: " + why->message, why->expected);
  }
}

LoadResult Loader::run(std::string_view text, std::string source, std::string stem,
                       const std::vector<std::string>& overrides) {
  LoadResult result;
  if (auto deep = find_excessive_nesting(text)) {
    report({label_, deep->first, deep->second}, "",
           fmt::format("syntax error: keys nested more than {} levels deep", kMaxNesting),
           "a scene file of [table] headers and key = value lines");
    result.problems = std::move(problems_);
    return result;
  }
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(label_));
  } catch (const toml::parse_error& e) {
    // toml++ stops at the first syntax error, so this is the only problem it can tell about.
    const auto& b = e.source().begin;
    report({label_, std::max(1, static_cast<int>(b.line)), std::max(1, static_cast<int>(b.column))}, "",
           fmt::format("syntax error: {}", e.description()), "");
    result.problems = std::move(problems_);
    return result;
  }
  ParsedOverrides parsed = parse_overrides(overrides);
  problems_ = std::move(parsed.problems);
  walk_file(root);
  for (const auto& o : parsed.items) add_override(o);
  check_values();
  check_required();
  Scene scene = build(std::move(source), std::move(stem));
  check_cross(scene);
  check_unused(scene);

  // File problems first, then the overrides in command-line order; each in line and column order.
  std::stable_sort(problems_.begin(), problems_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    const bool a_set = a.file == "--set", b_set = b.file == "--set";
    return std::tie(a_set, a.line, a.column) < std::tie(b_set, b.line, b.column);
  });
  if (problems_.empty()) result.scene = std::move(scene);
  result.problems = std::move(problems_);
  return result;
}

LoadResult load_guarded(std::string_view text, std::string label, std::string stem,
                        const std::vector<std::string>& overrides) {
  try {
    Loader loader(label);
    return loader.run(text, label, std::move(stem), overrides);
  } catch (const std::exception& e) {
    // Only allocation failure can get here; it is still reported, not thrown.
    LoadResult r;
    r.problems.push_back({label, 1, 1, "", fmt::format("internal error while loading: {}", e.what()), ""});
    return r;
  }
}

}  // namespace

LoadResult load_scene_text(std::string_view text, std::string_view source_name,
                           const std::vector<std::string>& overrides) {
  const std::string label(source_name);
  return load_guarded(text, label, std::filesystem::path(label).stem().string(), overrides);
}

LoadResult load_scene_file(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const std::string label = file.string();
  std::string text;
  try {
    text = compare::read_file_bounded(file, compare::kMaxTextInputBytes, "scene file");
  } catch (const compare::InputError& e) {
    LoadResult r;
    r.problems.push_back({label, 1, 1, "", e.reason(), "a readable TOML scene file"});
    return r;
  }
  return load_guarded(text, label, file.stem().string(), overrides);
}

LoadResult load_default_scene(const std::vector<std::string>& overrides) {
  return load_guarded(default_scene_text(), std::string(kBuiltinSource), "default", overrides);
}

}  // namespace silofill::scene
