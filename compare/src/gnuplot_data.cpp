#include "gnuplot_data.hpp"

#include <fmt/format.h>

#include <fstream>

#include "silofill/compare/atomic_file.hpp"

namespace silofill::compare {

std::string gnuplot_quoted(std::string_view text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

GnuplotDataFiles::~GnuplotDataFiles() {
  for (const auto& f : files_) {
    std::error_code ec;
    std::filesystem::remove(f, ec);
  }
}

std::string GnuplotDataFiles::add_rows(const std::vector<std::vector<double>>& rows) {
  fmt::memory_buffer text;
  for (const std::vector<double>& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c)
      fmt::format_to(std::back_inserter(text), "{}{:.18e}", c ? " " : "", row[c]);
    text.push_back('\n');
  }
  return add_text(std::string_view(text.data(), text.size()));
}

std::string GnuplotDataFiles::add_text(std::string_view text) {
  std::filesystem::path file = stem_;
  file += fmt::format(".data{}", files_.size());
  files_.push_back(file);
  std::ofstream out(file, std::ios::binary);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw OutputError("cannot write the figure's data to " + file.string());
  return gnuplot_quoted(file.string());
}

}  // namespace silofill::compare
