// A figure as three files a user can restyle: STEM.csv (the data, one x/y/err column triple per series),
// STEM.gp (a gnuplot script that reads STEM.csv from its own directory and writes STEM.png through
// pngcairo; `gnuplot STEM.gp` in that directory remakes the PNG) and STEM.png. All three atomically.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace silofill::compare {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> err;           // empty: no error bars
  std::string style = "lines lw 2";  // gnuplot "with" clause (yerrorbars is used when err is given and
                                     // the style is "points ...": "points pt 7" -> "yerrorbars pt 7")
};

struct PlotPanel {
  std::string title, xlabel, ylabel;
  std::vector<PlotSeries> series;
  std::string key = "top left";
  bool log_x = false, log_y = false;
  std::string extra{};  // further gnuplot commands for this panel, e.g. "set yrange [0:1]"
  // x ranges shaded behind the data (a fit window), and vertical marks with a label at the top (where a
  // theory is not expected to hold): drawn in this panel only.
  std::vector<std::pair<double, double>> shaded{};
  std::vector<std::pair<double, std::string>> marks{};
};

struct FigureSpec {
  std::string title;
  PlotPanel main;
  std::optional<PlotPanel> residual;  // drawn right below the main panel, e.g. the pulls of a fitted model
  std::optional<PlotPanel> inset;     // drawn as a strip below the main panel (never over the data)
  std::vector<std::string> comments;  // provenance, written at the top of the .csv and the .gp
  int width = 1000, height = 900;
};

// Writes DIR/STEM.csv, DIR/STEM.gp, DIR/STEM.png and returns the three paths. Throws OutputError when
// gnuplot fails or writes nothing.
std::vector<std::filesystem::path> write_figure(const std::filesystem::path& dir, const std::string& stem,
                                                const FigureSpec& figure);

}  // namespace silofill::compare
