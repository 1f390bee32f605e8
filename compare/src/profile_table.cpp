#include "silofill/compare/profile_table.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/bounded_read.hpp"

namespace silofill::compare {

std::size_t ProfileTable::rows() const {
  if (!numeric.empty()) return numeric.front().size();
  if (!text.empty()) return text.front().size();
  return 0;
}

void ProfileTable::add_column(std::string name, std::vector<double> values) {
  if (!text.empty()) throw std::logic_error("numeric columns come before text columns");
  if (rows() != 0 && values.size() != rows())
    throw std::logic_error("column " + name + " has the wrong length");
  columns.push_back(std::move(name));
  numeric.push_back(std::move(values));
}

void ProfileTable::add_text_column(std::string name, std::vector<std::string> values) {
  if (rows() != 0 && values.size() != rows())
    throw std::logic_error("column " + name + " has the wrong length");
  text_column_names.push_back(name);
  columns.push_back(std::move(name));
  text.push_back(std::move(values));
}

std::string to_csv(const ProfileTable& table) {
  fmt::memory_buffer out;
  for (const std::string& line : table.comments) fmt::format_to(std::back_inserter(out), "# {}\n", line);
  fmt::format_to(std::back_inserter(out), "{}\n", fmt::join(table.columns, ","));
  for (std::size_t row = 0; row < table.rows(); ++row) {
    bool first = true;
    for (const auto& column : table.numeric) {
      const double v = column[row];
      if (!first) out.push_back(',');
      first = false;
      if (std::isfinite(v)) {
        fmt::format_to(std::back_inserter(out), "{:.17g}", v);
      } else {
        fmt::format_to(std::back_inserter(out), "{}", std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"));
      }
    }
    for (const auto& column : table.text) {
      if (!first) out.push_back(',');
      first = false;
      fmt::format_to(std::back_inserter(out), "{}", column[row]);
    }
    out.push_back('\n');
  }
  return fmt::to_string(out);
}

void write_csv(const std::filesystem::path& path, const ProfileTable& table) {
  write_file_atomically(path, to_csv(table));
}

ProfileTable read_csv(const std::filesystem::path& path) {
  return parse_csv(read_file_bounded(path, kMaxTableInputBytes, "profile table"), path.string());
}

ProfileTable parse_csv(std::string_view text, std::string_view source) {
  ProfileTable table;
  std::istringstream in{std::string(text)};
  std::string line;
  int line_number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.rfind("# ", 0) == 0) {
      table.comments.push_back(line.substr(2));
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!have_header) {
      if (cells.empty())
        throw std::runtime_error(fmt::format("{}:{}: empty header line", source, line_number));
      table.columns = cells;
      table.numeric.assign(cells.size(), {});
      have_header = true;
      continue;
    }
    if (cells.size() != table.columns.size())
      throw std::runtime_error(fmt::format("{}:{}: expected {} columns, got {}", source, line_number,
                                           table.columns.size(), cells.size()));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      double v = std::nan("");
      if (cells[c] != "nan") {
        const auto [end, ec] = std::from_chars(cells[c].data(), cells[c].data() + cells[c].size(), v);
        if (ec != std::errc() || end != cells[c].data() + cells[c].size()) v = std::nan("");  // a text cell
      }
      table.numeric[c].push_back(v);
    }
  }
  if (!have_header) throw std::runtime_error(std::string(source) + ": no header line");
  return table;
}

}  // namespace silofill::compare
