// write_figure: the PNG, its data and its script, and the script remakes the PNG from the data.
#include "silofill/compare/figure_files.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using namespace silofill::compare;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(FigureFiles, WritesPngCsvAndScriptWithInsetAndErrorBars) {
  const fs::path dir = fs::temp_directory_path() / ("silofill-figure-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  FigureSpec f;
  f.title = "test figure";
  f.comments = {"seed 1"};
  f.main = {"main", "x (lattice constants)", "R (particles)", {}, "top left"};
  f.main.series.push_back({"data", {1, 2, 3}, {1, 2.1, std::nan("")}, {0.1, 0.1, 0.1}, "points pt 7"});
  f.main.series.push_back({"line", {0, 4}, {0, 4}, {}, "lines lw 2"});
  f.inset = PlotPanel{"inset", "x", "y", {{"it's quoted", {1, 2}, {2, 1}, {}, "lines"}}, "top right"};
  const auto files = write_figure(dir, "fig", f);
  ASSERT_EQ(files.size(), 3u);
  for (const fs::path& p : files) EXPECT_GT(fs::file_size(p), 0u) << p;
  const std::string csv = read(dir / "fig.csv");
  // A plain CSV: the named header row first, no comment lines.
  EXPECT_EQ(csv.rfind("data_x,data_y,data_err,line_x,line_y,line_err,it_s_quoted_x,", 0), 0u) << csv;
  EXPECT_EQ(csv.find('#'), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n3,nan,0.1,nan,nan,nan"), std::string::npos) << csv;
  const std::string gp = read(dir / "fig.gp");
  EXPECT_NE(gp.find("# seed 1"), std::string::npos);
  EXPECT_NE(gp.find("#   data_x, data_y, data_err (columns 1-3): data"), std::string::npos) << gp;
  EXPECT_NE(gp.find("yerrorbars pt 7"), std::string::npos) << gp;
  EXPECT_NE(gp.find("pngcairo"), std::string::npos);
  // The script alone remakes the figure from the CSV.
  fs::remove(dir / "fig.png");
  const std::string cmd = "cd '" + dir.string() + "' && " + SILOFILL_GNUPLOT_TEST + " fig.gp 2>/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_GT(fs::file_size(dir / "fig.png"), 0u);
  fs::remove_all(dir);
}

// A residual panel right under the main one, with a shaded window and a mark: each drawn in its own panel
// only (undone after its plot), and the residual's x range is the main panel's.
TEST(FigureFiles, ResidualPanelWithShadedWindowAndMarks) {
  const fs::path dir = fs::temp_directory_path() / ("silofill-figure-res-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  FigureSpec f;
  f.title = "fit";
  f.main = {"main", "x", "y", {}, "top left"};
  f.main.series.push_back({"data", {1, 2, 3}, {1, 2, 3}, {0.1, 0.1, 0.1}, "points pt 7"});
  f.main.shaded = {{1.5, 2.5}};
  f.main.marks = {{2.0, "inner zone"}};
  f.residual = PlotPanel{"pulls", "x", "pull", {{"pull", {1, 2, 3}, {0.5, -1, 0.2}, {}, "points"}}, "off"};
  f.inset = PlotPanel{"inset", "x", "y", {{"it", {1, 2}, {2, 1}, {}, "lines"}}, "top right"};
  write_figure(dir, "fig", f);
  EXPECT_GT(fs::file_size(dir / "fig.png"), 0u);
  const std::string gp = read(dir / "fig.gp");
  EXPECT_NE(gp.find("set object 1 rect from 1.5, graph 0 to 2.5, graph 1"), std::string::npos) << gp;
  EXPECT_NE(gp.find("unset object 1"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set label 11 'inner zone'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set xrange [GPVAL_X_MIN:GPVAL_X_MAX]"), std::string::npos) << gp;
  // The residual's series follow the main panel's in the CSV (columns 4-6), the inset's after them.
  EXPECT_NE(gp.find("datafile using 4:5 with points title 'pull'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("datafile using 7:8 with lines title 'it'"), std::string::npos) << gp;
  fs::remove_all(dir);
}

// Column names from the labels: up to the first '(', ',' or '=', unique, never starting with a digit.
TEST(FigureFiles, ColumnNamesFromLabels) {
  const fs::path dir = fs::temp_directory_path() / ("silofill-figure-names-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  FigureSpec f;
  f.main = {"main", "x", "y", {}, "top left"};
  for (const char* label : {"lattice (mean +- standard error)", "continuum, joint fit (chi2/dof = 4.1)",
                            "theta_up = 57.00 deg", "+3", "-3", "lattice (members)"})
    f.main.series.push_back({label, {1, 2}, {1, 2}, {}, "lines"});
  write_figure(dir, "fig", f);
  const std::string csv = read(dir / "fig.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "lattice_x,lattice_y,lattice_err,continuum_x,continuum_y,continuum_err,theta_up_x,theta_up_y,"
            "theta_up_err,series_3_x,series_3_y,series_3_err,series_4_x,series_4_y,series_4_err,lattice_2_x,"
            "lattice_2_y,lattice_2_err");
  fs::remove_all(dir);
}

TEST(FigureFiles, UnwritableDirectoryThrows) {
  FigureSpec f;
  f.main.series.push_back({"data", {1}, {1}, {}, "lines"});
  EXPECT_THROW(write_figure("/proc/silofill-no-such-dir", "fig", f), std::exception);
}

}  // namespace
