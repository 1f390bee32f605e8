// Wording of scene diagnostics: the one-line format and the helpers that make messages specific
// (shortest number text, "did you mean", safe echo of user text).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "schema.hpp"
#include "silofill/scene/scene.hpp"

namespace silofill::scene {

std::string Diagnostic::format() const {
  // A syntax error or an unreadable file concerns no key; "FILE:1:1: : ..." would read like a bug.
  std::string out = fmt::format("{}:{}:{}: ", file, line, column);
  if (!key.empty()) out += key + ": ";
  out += message;
  if (!expected.empty()) out += " (expected " + expected + ")";
  return out;
}

namespace schema {
namespace {

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

// Optimal string alignment distance, case-insensitive: a swapped pair of letters ("rt_from") or a
// wrong case ("l" for "L") is one typo, not two.
std::size_t typo_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

}  // namespace

std::string format_double(double x) { return fmt::format("{}", x); }

std::string join_names(const std::vector<std::string_view>& names) {
  std::string out;
  for (auto n : names) out += fmt::format("{}{}", out.empty() ? "" : ", ", n);
  return out;
}

std::string printable(std::string_view text) {
  constexpr std::size_t kMax = 60;
  std::string out;
  for (char c : text.substr(0, kMax)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      out += fmt::format("\\x{:02x}", u);
    else
      out += c;
  }
  if (text.size() > kMax) out += "...";
  return out;
}

std::optional<std::string_view> nearest_name(std::string_view word,
                                             const std::vector<std::string_view>& candidates) {
  // Long input is never a typo of a schema name, and the distance table would grow with it.
  if (word.empty() || word.size() > 64) return std::nullopt;
  std::optional<std::string_view> best;
  std::size_t best_distance = 0;
  for (auto c : candidates) {
    const std::size_t d = typo_distance(word, c);
    // Allow about one typo per three letters, at most three; and never as many edits as the longer
    // name has letters, or "x" would be "corrected" to "L".
    const std::size_t allowed = std::clamp<std::size_t>(c.size() / 3, 1, 3);
    if (d > allowed || d >= std::max(word.size(), c.size())) continue;
    if (!best || d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

ValueProblem unknown_name(std::string_view what, std::string_view word,
                          const std::vector<std::string_view>& candidates) {
  ValueProblem p{fmt::format("unknown {} '{}'", what, printable(word)), "one of: " + join_names(candidates)};
  if (auto near = nearest_name(word, candidates)) p.expected += fmt::format("; did you mean '{}'?", *near);
  return p;
}

}  // namespace schema
}  // namespace silofill::scene
