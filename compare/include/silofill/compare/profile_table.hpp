// A table of profiles (one row per x) and its CSV form: `# ` comment lines first (provenance and every
// resolved parameter), then one header line of column names, then rows with doubles in 17 significant
// digits so that a reader recovers every bit. A non-finite value is written as `nan`.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace silofill::compare {

struct ProfileTable {
  std::vector<std::string> comments;  // written as "# <line>"
  std::vector<std::string> columns;
  std::vector<std::vector<double>> numeric;    // numeric[c][row] for each numeric column, in column order
  std::vector<std::string> text_column_names;  // extra text columns appended after the numeric ones
  std::vector<std::vector<std::string>> text;  // text[c][row]

  std::size_t rows() const;
  void add_column(std::string name, std::vector<double> values);
  void add_text_column(std::string name, std::vector<std::string> values);
};

std::string to_csv(const ProfileTable& table);
void write_csv(const std::filesystem::path& path, const ProfileTable& table);  // atomic

// Reads back a CSV written by write_csv (comments skipped, numeric columns only parsed as doubles;
// `nan` accepted). Throws std::runtime_error naming the line on malformed input.
ProfileTable read_csv(const std::filesystem::path& path);
// The same from text; source names it in the messages ("FILE:LINE: ..."). Throws std::runtime_error.
ProfileTable parse_csv(std::string_view text, std::string_view source);

}  // namespace silofill::compare
