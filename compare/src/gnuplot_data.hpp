// The data of a gnuplot figure in files beside it, not inline. gnuplot reads inline data ('-') from its pipe
// one byte per read(2): 920 kB took 922 541 reads and 1.6 s, against 0.36 s from a file (2026-12-21), and
// a run's two pile snapshots took 7 and 14 s of the 27 s of `silofill run mixture-A --members 2`.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace silofill::compare {

// A gnuplot string: single-quoted, a quote inside doubled.
std::string gnuplot_quoted(std::string_view text);

// The data files of one figure, STEM.data0, STEM.data1, ..., removed when it goes out of scope (the figure
// drawn or failed). STEM is the figure's temporary file, so they sit beside it and share its unique name.
class GnuplotDataFiles {
 public:
  explicit GnuplotDataFiles(std::filesystem::path stem) : stem_(std::move(stem)) {}
  GnuplotDataFiles(const GnuplotDataFiles&) = delete;
  GnuplotDataFiles& operator=(const GnuplotDataFiles&) = delete;
  ~GnuplotDataFiles();

  // Writes ROWS, one line each, every value as "%.18e" (the text gnuplot-iostream's send1d wrote, so the
  // figure is the same to the bit), and returns the file's name quoted for a plot command.
  std::string add_rows(const std::vector<std::vector<double>>& rows);
  // Writes TEXT as it is and returns the file's name quoted for a plot command.
  std::string add_text(std::string_view text);

 private:
  std::filesystem::path stem_;
  std::vector<std::filesystem::path> files_;
};

}  // namespace silofill::compare
