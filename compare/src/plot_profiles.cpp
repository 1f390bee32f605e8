#include "silofill/compare/plot_profiles.hpp"

#include <fmt/format.h>
#include <gnuplot-iostream.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <tuple>
#include <utility>

#include "gnuplot_data.hpp"
#include "silofill/compare/atomic_file.hpp"

namespace silofill::compare {
namespace {

// The series' finite points, as (x, y) or (x, y, z) rows.
std::vector<std::vector<double>> finite_points(const Series& s, const Panel& panel) {
  std::vector<std::vector<double>> points;
  for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
    if (!(std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && (!panel.log_x || s.x[i] > 0) &&
          (!panel.log_y || s.y[i] > 0)))
      continue;
    std::vector<double> row{s.x[i], s.y[i]};
    for (const std::vector<double>& c : s.more) row.push_back(i < c.size() ? c[i] : std::nan(""));
    if (std::all_of(row.begin(), row.end(), [](double v) { return std::isfinite(v); })) points.push_back(row);
  }
  return points;
}

}  // namespace

void plot_png(const std::filesystem::path& path, const Figure& figure) {
  produce_file_atomically(path, [&](const std::filesystem::path& tmp) {
    {
      GnuplotDataFiles files(tmp);  // removed once gnuplot has drawn (the pipe closed below)
      // "|| true": a failed figure is told by its missing file and the log, not by gnuplot-iostream's
      // "pclose returned error" on stderr (issue 17 item 18).
      Gnuplot gp(std::string(SILOFILL_GNUPLOT) + " 2>" + (tmp.string() + ".log") + " || true");
      const int rows = static_cast<int>((figure.panels.size() + figure.columns - 1) / figure.columns);
      gp << fmt::format("set terminal pngcairo size {},{} noenhanced font 'sans,10'\n", figure.width,
                        figure.height);
      gp << "set output " << gnuplot_quoted(tmp.string()) << "\n";
      gp << "set grid\nset key top left\n";
      gp << fmt::format("set multiplot layout {},{} title {}\n", rows, figure.columns,
                        gnuplot_quoted(figure.title));
      for (const Panel& panel : figure.panels) {
        gp << "set title " << gnuplot_quoted(panel.title) << "\n";
        gp << "set xlabel " << gnuplot_quoted(panel.xlabel) << "\nset ylabel " << gnuplot_quoted(panel.ylabel)
           << "\n";
        gp << (panel.log_x ? "set logscale x\n" : "unset logscale x\n");
        gp << (panel.log_y ? "set logscale y\n" : "unset logscale y\n");
        gp << "set key " << panel.key << "\n";
        if (!panel.extra.empty()) gp << panel.extra << "\n";
        std::vector<std::vector<std::vector<double>>> data;
        for (const Series& s : panel.series) data.push_back(finite_points(s, panel));
        // A panel without a finite point (no member reached the steady state) says so: gnuplot cannot
        // scale an empty plot and would fail the figure.
        if (std::all_of(data.begin(), data.end(), [](const auto& d) { return d.empty(); })) {
          gp << "unset logscale x\nunset logscale y\nset label 1 'no data' at graph 0.5,0.5 center\n";
          gp << "plot [0:1][0:1] NaN notitle\nunset label 1\n";
          if (!panel.extra.empty()) gp << "unset label\nunset colorbox\nset autoscale\n";
          continue;
        }
        std::string plot = "plot ";
        for (std::size_t i = 0; i < panel.series.size(); ++i) {
          const Series& s = panel.series[i];
          if (data[i].empty()) data[i].push_back(std::vector<double>(2 + s.more.size(), std::nan("")));
          std::string columns = "1:2";
          for (std::size_t c = 0; c < s.more.size(); ++c) columns += fmt::format(":{}", c + 3);
          plot += fmt::format("{}{} using {} with {} title {}", i ? ", " : "", files.add_rows(data[i]),
                              columns, s.style, gnuplot_quoted(s.label));
        }
        gp << plot << "\n";
        // What extra set stays with this panel.
        if (!panel.extra.empty()) gp << "unset label\nunset colorbox\nset autoscale\nset xtics autofreq\nset ytics autofreq\n";
      }
      gp << "unset multiplot\nset output\n";
    }  // closing the pipe waits for gnuplot to finish
    std::ifstream log(tmp.string() + ".log");
    std::string messages((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    std::filesystem::remove(tmp.string() + ".log");
    std::error_code ec;
    if (!std::filesystem::exists(tmp, ec) || std::filesystem::file_size(tmp, ec) == 0)
      throw OutputError("gnuplot produced no plot for " + path.string() +
                        (messages.empty() ? "" : ": " + messages));
  });
}

}  // namespace silofill::compare
