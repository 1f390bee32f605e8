// Profile plots with gnuplot (through gnuplot-iostream): a grid of panels, each with one or more series,
// written as PNG (pngcairo) atomically. Angles are converted to degrees by the caller (reports only).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace silofill::compare {

struct Series {
  std::string label;
  std::vector<double> x, y;
  std::string style = "lines lw 2";  // gnuplot "with" clause
  // Further columns after x and y, each one value per point: y errors for an error-bar style
  // ("yerrorbars", "yerrorlines"), the colour value of a "... palette" style, the cell edges of
  // "boxxyerror" (x, y, x_lo, x_hi, y_lo, y_hi[, colour]). A point with a non-finite value in any column
  // is dropped.
  std::vector<std::vector<double>> more{};
};

struct Panel {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  bool log_x = false, log_y = false;  // logarithmic axes (non-positive points are dropped)
  std::string key = "top left";       // gnuplot key placement, e.g. "outside right"
  std::string extra{};                // further gnuplot commands for this panel (reset after it)
};

struct Figure {
  std::string title;
  std::vector<Panel> panels;
  int columns = 2;
  int width = 1200, height = 900;
};

// Runs gnuplot; throws OutputError (atomic_file.hpp) if it fails or writes nothing. Non-finite points are
// dropped (gnuplot would break the line there anyway).
void plot_png(const std::filesystem::path& path, const Figure& figure);

}  // namespace silofill::compare
