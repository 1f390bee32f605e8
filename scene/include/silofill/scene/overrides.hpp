// Internal: command-line `--set table.key=value` overrides, parsed into TOML values that the loader
// validates exactly like keys read from the scene file.
#pragma once

#include <toml++/toml.h>

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "silofill/scene/scene.hpp"

namespace silofill::scene {

struct Override {
  int index = 0;         // 1-based position among the --set options: the diagnostic's "line"
  std::string table;     // "silo"
  std::string name;      // "L"; may contain dots when the user wrote too many, which the loader reports
  int value_column = 1;  // 1-based column of the value in "key=value"
  toml::table holder;    // the parsed value, stored under "v" so that it owns a node

  const toml::node& value() const { return *holder.get("v"); }
};

struct ParsedOverrides {
  std::vector<Override> items;
  std::vector<Diagnostic> problems;  // malformed overrides; they produce no item
};

ParsedOverrides parse_overrides(const std::vector<std::string>& overrides);

// `base` with `on_top` laid over it: a key of on_top replaces the same key of base (as written, "key=..."),
// since the loader refuses one key in two --set (issue 17 item 15). For what silofill itself layers over
// the user's overrides (a systematic of `bench lattice`, a sweep's axis over its `set`).
std::vector<std::string> layered_overrides(const std::vector<std::string>& base,
                                           const std::vector<std::string>& on_top);

// toml++ recurses once per nesting level while parsing, so keys like [a.a.a...] a few ten thousand
// levels deep overflow the stack. Returns the 1-based line and column where TOML text first nests more
// than kMaxNesting levels (counting dotted-key parts, inline tables and arrays); empty when it does not.
inline constexpr int kMaxNesting = 512;
std::optional<std::pair<int, int>> find_excessive_nesting(std::string_view text);

}  // namespace silofill::scene
