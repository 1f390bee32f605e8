// Reading members.csv and members-summary.csv back (member_table.hpp): every problem is a MemberTableError
// naming the file, the line and what was expected.
#include <fmt/format.h>

#include <charconv>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include "member_table.hpp"
#include "member_table_columns.hpp"
#include "silofill/compare/bounded_read.hpp"

namespace silofill::study {
namespace {

namespace fs = std::filesystem;

// One CSV file: its header's column positions and its data rows, split at commas.
class Table {
 public:
  Table(const fs::path& file, const std::vector<std::string>& required) : file_(file) {
    if (!fs::exists(file)) fail(0, "no such file", "the file `silofill run` writes beside summary.json");
    std::string text;
    try {
      text = compare::read_file_bounded(file, compare::kMaxTableInputBytes, "member table");
    } catch (const compare::InputError& e) {
      fail(0, e.reason(), "a readable CSV file");
    }
    split_lines(text);
    if (lines_.empty()) fail(1, "empty file", "a header row naming the columns");
    const std::vector<std::string_view> names = fields(0);
    for (std::size_t i = 0; i < names.size(); ++i) index_[std::string(names[i])] = i;
    for (const std::string& n : required)
      if (!index_.count(n)) fail(1, fmt::format("the header has no column '{}'", n),
                                 fmt::format("a header row naming {}", joined(required)));
  }

  std::size_t rows() const { return lines_.size() - 1; }

  // Row r's (0-based, after the header) fields, checked for the header's count.
  std::vector<std::string_view> row(std::size_t r) const {
    std::vector<std::string_view> f = fields(r + 1);
    if (f.size() != index_.size())
      fail(r + 2, fmt::format("{} fields", f.size()), fmt::format("{}, one per header column", index_.size()));
    return f;
  }

  double real(const std::vector<std::string_view>& f, std::size_t r, const std::string& column) const {
    const std::string_view s = f[index_.at(column)];
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size())
      fail(r + 2, fmt::format("{} '{}'", column, s), "a number");
    return v;
  }

  std::int64_t integer(const std::vector<std::string_view>& f, std::size_t r, const std::string& column) const {
    const std::string_view s = f[index_.at(column)];
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size())
      fail(r + 2, fmt::format("{} '{}'", column, s), "an integer");
    return v;
  }

  // An integer in [lo, hi].
  std::int64_t bounded(const std::vector<std::string_view>& f, std::size_t r, const std::string& column,
                       std::int64_t lo, std::int64_t hi) const {
    const std::int64_t v = integer(f, r, column);
    if (v < lo || v > hi) fail(r + 2, fmt::format("{} {}", column, v), fmt::format("{} in [{}, {}]", column, lo, hi));
    return v;
  }

  [[noreturn]] void fail(std::size_t line, const std::string& what, const std::string& expected) const {
    const std::string where = line > 0 ? fmt::format("{}:{}", file_.string(), line) : file_.string();
    throw MemberTableError(fmt::format("{}: {} (expected {})", where, what, expected));
  }

 private:
  static std::string joined(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ",") + n;
    return s;
  }

  void split_lines(const std::string& text) {
    std::size_t start = 0;
    while (start < text.size()) {
      std::size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      std::string line = text.substr(start, end - start);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines_.push_back(std::move(line));
      start = end + 1;
    }
    while (!lines_.empty() && lines_.back().empty()) lines_.pop_back();
  }

  std::vector<std::string_view> fields(std::size_t line) const {
    std::vector<std::string_view> out;
    const std::string_view s = lines_[line];
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = s.find(',', start);
      out.push_back(s.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      if (comma == std::string_view::npos) return out;
      start = comma + 1;
    }
  }

  fs::path file_;
  std::vector<std::string> lines_;
  std::map<std::string, std::size_t> index_;
};

void size_profiles(lattice::MemberProfiles& m, std::size_t n, bool two_species) {
  for (std::vector<double>* v : {&m.h, &m.R, &m.J, &m.F, &m.JF, &m.R_moving}) v->assign(n, 0.0);
  if (!two_species) return;
  m.R_up.assign(n, 0.0);
  m.J_up.assign(n, 0.0);
  m.deposited.assign(n, 0);
  m.deposited_up.assign(n, 0);
}

void read_profiles(const fs::path& file, std::vector<lattice::MemberProfiles>& out, int columns,
                   bool two_species) {
  const Table t(file, member_profile_columns(two_species));
  const auto n = static_cast<std::size_t>(columns);
  if (t.rows() != out.size() * n)
    t.fail(t.rows() + 1, fmt::format("{} rows", t.rows()),
           fmt::format("{} members x {} columns = {} rows", out.size(), n, out.size() * n));
  for (lattice::MemberProfiles& m : out) size_profiles(m, n, two_species);
  std::vector<bool> seen(out.size() * n, false);
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::vector<std::string_view> f = t.row(r);
    const auto i = static_cast<std::size_t>(t.bounded(f, r, "member", 0, static_cast<std::int64_t>(out.size()) - 1));
    const auto b = static_cast<std::size_t>(t.bounded(f, r, "column", 0, columns - 1));
    if (seen[i * n + b]) t.fail(r + 2, fmt::format("member {} column {} again", i, b), "each once");
    seen[i * n + b] = true;
    lattice::MemberProfiles& m = out[i];
    m.h[b] = t.real(f, r, "h");
    m.R[b] = t.real(f, r, "R");
    m.J[b] = t.real(f, r, "J");
    m.F[b] = t.real(f, r, "F");
    m.JF[b] = t.real(f, r, "JF");
    m.R_moving[b] = t.real(f, r, "R_moving");
    if (!two_species) continue;
    m.R_up[b] = t.real(f, r, "R_up");
    m.J_up[b] = t.real(f, r, "J_up");
    m.deposited[b] = t.integer(f, r, "deposited");
    m.deposited_up[b] = t.integer(f, r, "deposited_up");
  }
}

std::uint32_t step(const Table& t, const std::vector<std::string_view>& f, std::size_t r, const char* column) {
  return static_cast<std::uint32_t>(t.bounded(f, r, column, 0, UINT32_MAX));
}

void read_summary_row(const Table& t, std::size_t r, std::vector<lattice::MemberProfiles>& out,
                      std::vector<bool>& seen) {
  const std::vector<std::string_view> f = t.row(r);
  const auto i = static_cast<std::size_t>(t.bounded(f, r, "member", 0, static_cast<std::int64_t>(out.size()) - 1));
  if (seen[i]) t.fail(r + 2, fmt::format("member {} again", i), "each member once");
  seen[i] = true;
  lattice::MemberProfiles& m = out[i];
  m.samples = static_cast<int>(t.bounded(f, r, "samples", 0, INT32_MAX));
  m.window_steps = t.integer(f, r, "window_steps");
  m.steady = t.bounded(f, r, "steady", 0, 1) == 1;
  m.reach_step = step(t, f, r, "reach_step");
  m.steady_step = step(t, f, r, "steady_step");
  m.end_step = step(t, f, r, "end_step");
  m.rolling_mean = t.real(f, r, "rolling_mean");
  m.rolling_cv = t.real(f, r, "rolling_cv");
  m.quiet_steps = t.integer(f, r, "quiet_steps");
  m.present = t.integer(f, r, "present");
  m.present_up = t.integer(f, r, "present_up");
  m.final_mean_height_rows = t.real(f, r, "final_mean_height_rows");
  for (std::size_t k = 0; k < kCounterNames.size(); ++k) {
    m.counters.*lattice::Counters::kFields[k] = t.integer(f, r, std::string("counters.") + kCounterNames[k]);
    m.window_counters.*lattice::Counters::kFields[k] = t.integer(f, r, std::string("window.") + kCounterNames[k]);
  }
}

void read_summary(const fs::path& file, std::vector<lattice::MemberProfiles>& out) {
  const Table t(file, member_summary_columns());
  if (t.rows() != out.size())
    t.fail(t.rows() + 1, fmt::format("{} rows", t.rows()), fmt::format("one row per member, {}", out.size()));
  std::vector<bool> seen(out.size(), false);
  for (std::size_t r = 0; r < t.rows(); ++r) read_summary_row(t, r, out, seen);
}

}  // namespace

std::vector<lattice::MemberProfiles> read_member_tables(const fs::path& dir, int members, int columns,
                                                        bool two_species) {
  std::vector<lattice::MemberProfiles> out(static_cast<std::size_t>(members));
  read_summary(dir / kMembersSummaryFile, out);
  read_profiles(dir / kMembersFile, out, columns, two_species);
  return out;
}

}  // namespace silofill::study
