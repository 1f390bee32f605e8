// `--set table.key=value`: split, read the value as TOML (or as a plain string, so that
// `--set theory.rt_form=minus` needs no shell quoting), and report malformed overrides. Whether the key
// exists and the value fits is decided by the loader, with the same checks as for the file.
#include "silofill/scene/overrides.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "schema.hpp"

namespace silofill::scene {
namespace {

constexpr std::string_view kExample = "table.key=value, e.g. silo.L=300";

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

bool has_empty_part(std::string_view dotted) {
  if (dotted.empty() || dotted.front() == '.' || dotted.back() == '.') return true;
  return dotted.find("..") != std::string_view::npos;
}

// "L" alone: point at the tables that hold a key of that name.
std::string without_table_hint(std::string_view name) {
  std::vector<std::string_view> holders;
  for (const auto& t : schema::tables())
    for (auto n : schema::accepted_names(t))
      if (n == name) holders.push_back(t.name);
  std::string hint(kExample);
  for (auto t : holders) hint += fmt::format("; did you mean '{}.{}'?", t, name);
  return hint;
}

toml::table read_value(std::string_view raw) {
  if (!find_excessive_nesting(raw)) {
    try {
      toml::table parsed = toml::parse("v = " + std::string(raw));
      // More than one key means the text smuggled in lines of its own: it is not one TOML value.
      if (parsed.size() == 1 && parsed.contains("v")) return parsed;
    } catch (const toml::parse_error&) {
      // not a TOML value: taken as a string below
    }
  }
  toml::table holder;
  holder.insert_or_assign("v", std::string(trim(raw)));
  return holder;
}

}  // namespace

std::optional<std::pair<int, int>> find_excessive_nesting(std::string_view text) {
  // Only an upper bound is needed, so dotted keys are counted generously: every '.' between key
  // characters, quoted parts or blanks extends the current chain, and '{' or '[' nests below the chain
  // before it. Strings and comments are skipped so that dots inside them do not count.
  enum class In { code, comment, basic, literal, ml_basic, ml_literal };
  In state = In::code;
  int line = 1, column = 0;
  std::vector<int> stack;
  int open_depth = 0, chain = 0, last_chain = 0;
  auto end_chain = [&] {
    if (chain > 0) last_chain = chain;
    chain = 0;
  };
  auto quote_run = [&](std::size_t i, char q) {
    std::size_t n = 0;
    while (i + n < text.size() && text[i + n] == q) ++n;
    return n;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      column = 0;
    } else {
      ++column;
    }
    switch (state) {
      case In::comment:
        if (c == '\n') state = In::code;
        continue;
      case In::basic:
      case In::ml_basic:
        if (c == '\\' && i + 1 < text.size() && text[i + 1] != '\n') {
          ++i;
          ++column;
        } else if (c == '"') {
          const std::size_t run = state == In::basic ? 1 : quote_run(i, '"');
          if (run >= (state == In::basic ? 1u : 3u)) state = In::code;
          i += run - 1;
          column += static_cast<int>(run - 1);
        } else if (c == '\n' && state == In::basic) {
          state = In::code;  // unterminated; the parser reports it
        }
        continue;
      case In::literal:
      case In::ml_literal:
        if (c == '\'') {
          const std::size_t run = state == In::literal ? 1 : quote_run(i, '\'');
          if (run >= (state == In::literal ? 1u : 3u)) state = In::code;
          i += run - 1;
          column += static_cast<int>(run - 1);
        } else if (c == '\n' && state == In::literal) {
          state = In::code;
        }
        continue;
      case In::code:
        break;
    }
    if (c == '"' || c == '\'') {
      const bool multi = quote_run(i, c) >= 3;
      state = c == '"' ? (multi ? In::ml_basic : In::basic) : (multi ? In::ml_literal : In::literal);
      if (multi) {
        i += 2;
        column += 2;
      }
    } else if (c == '.') {
      if (open_depth + ++chain > kMaxNesting) return std::pair{line, column};
    } else if (c == '{' || c == '[') {
      end_chain();
      stack.push_back(1 + last_chain);
      open_depth += stack.back();
      last_chain = 0;
      if (open_depth > kMaxNesting) return std::pair{line, column};
    } else if (c == '}' || c == ']') {
      end_chain();
      last_chain = 0;
      if (!stack.empty()) {
        open_depth -= stack.back();
        stack.pop_back();
      }
    } else if (c == '#') {
      end_chain();
      state = In::comment;
    } else if (c == '\n') {
      end_chain();
      last_chain = 0;
    } else if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '+' ||
                 c == ' ' || c == '\t')) {
      end_chain();  // '=', ',' and anything else that cannot be part of a dotted key
    }
  }
  return std::nullopt;
}

ParsedOverrides parse_overrides(const std::vector<std::string>& overrides) {
  ParsedOverrides out;
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const int index = static_cast<int>(i) + 1;
    const std::string_view text = overrides[i];
    auto problem = [&](std::string key, std::string message, std::string expected) {
      out.problems.push_back({"--set", index, 1, std::move(key), std::move(message), std::move(expected)});
    };
    const auto eq = text.find('=');
    if (eq == std::string_view::npos) {
      problem(schema::printable(trim(text)),
              fmt::format("missing '=' in --set '{}'", schema::printable(text)), std::string(kExample));
      continue;
    }
    const std::string_view key = trim(text.substr(0, eq));
    if (key.empty()) {
      problem("", fmt::format("empty key in --set '{}'", schema::printable(text)), std::string(kExample));
      continue;
    }
    const std::string shown_key = schema::printable(key);
    if (has_empty_part(key)) {
      problem(shown_key, fmt::format("malformed key '{}'", shown_key), std::string(kExample));
      continue;
    }
    const auto dot = key.find('.');
    if (dot == std::string_view::npos) {
      if (const auto* table = schema::find_table(key)) {
        std::vector<std::string> keys;
        for (auto n : schema::accepted_names(*table)) keys.push_back(fmt::format("{}.{}", key, n));
        problem(shown_key, fmt::format("names the table [{}], not a key", shown_key),
                fmt::format("one of its keys: {}", fmt::join(keys, ", ")));
      } else {
        problem(shown_key, fmt::format("unknown key '{}' without a table", shown_key),
                without_table_hint(key));
      }
      continue;
    }
    Override o;
    o.index = index;
    o.table = std::string(key.substr(0, dot));
    o.name = std::string(key.substr(dot + 1));
    o.value_column = static_cast<int>(eq) + 2;
    o.holder = read_value(text.substr(eq + 1));
    out.items.push_back(std::move(o));
  }
  return out;
}

std::vector<std::string> layered_overrides(const std::vector<std::string>& base,
                                           const std::vector<std::string>& on_top) {
  const auto key_of = [](const std::string& o) { return o.substr(0, o.find('=')); };
  std::vector<std::string> out;
  for (const std::string& b : base)
    if (std::none_of(on_top.begin(), on_top.end(),
                     [&](const std::string& t) { return key_of(t) == key_of(b); }))
      out.push_back(b);
  out.insert(out.end(), on_top.begin(), on_top.end());
  return out;
}

}  // namespace silofill::scene
