#include "silofill/compare/figure_files.hpp"

#include <fmt/format.h>
#include <gnuplot-iostream.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>

#include "silofill/compare/atomic_file.hpp"

namespace silofill::compare {
namespace {

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// For the shell: single quotes, a quote inside as '\\''.
std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "nan"; }

std::string with_clause(const PlotSeries& s) {
  if (!s.err.empty() && s.style.rfind("points", 0) == 0) return "yerrorbars" + s.style.substr(6);
  return s.style;
}

// Columns of series i (over main then inset): 3i+1, 3i+2, 3i+3.
std::string panel_commands(const PlotPanel& p, std::size_t first_series) {
  std::string g;
  g += "set title " + quoted(p.title) + "\n";
  g += "set xlabel " + quoted(p.xlabel) + "\nset ylabel " + quoted(p.ylabel) + "\n";
  g += p.log_x ? "set logscale x\n" : "unset logscale x\n";
  g += p.log_y ? "set logscale y\n" : "unset logscale y\n";
  g += "set key " + p.key + "\nset autoscale\n";
  if (!p.extra.empty()) g += p.extra + "\n";
  std::string undo;
  for (std::size_t i = 0; i < p.shaded.size(); ++i) {
    g += fmt::format(
        "set object {} rect from {}, graph 0 to {}, graph 1 behind fc rgb '#ececec' fs solid "
        "noborder\n",
        i + 1, number(p.shaded[i].first), number(p.shaded[i].second));
    undo += fmt::format("unset object {}\n", i + 1);
  }
  for (std::size_t i = 0; i < p.marks.size(); ++i) {
    g += fmt::format("set arrow {} from {}, graph 0 to {}, graph 1 nohead dt 3 lc rgb '#555555'\n", i + 1,
                     number(p.marks[i].first), number(p.marks[i].first));
    g += fmt::format("set label {} {} at {}, graph 0.97 left offset 0.5,0 font ',9'\n", i + 11,
                     quoted(p.marks[i].second), number(p.marks[i].first));
    undo += fmt::format("unset arrow {}\nunset label {}\n", i + 1, i + 11);
  }
  // A panel without a finite point says so: gnuplot cannot scale an empty plot and would fail the figure.
  const bool empty = std::none_of(p.series.begin(), p.series.end(), [](const PlotSeries& s) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) return true;
    return false;
  });
  if (empty)
    return g +
           "unset logscale x\nunset logscale y\nset label 1 'no data' at graph 0.5,0.5 center\n"
           "plot [0:1][0:1] NaN notitle\nunset label 1\n";
  g += "plot ";
  for (std::size_t i = 0; i < p.series.size(); ++i) {
    const PlotSeries& s = p.series[i];
    const std::size_t c = 3 * (first_series + i) + 1;
    const std::string cols =
        s.err.empty() ? fmt::format("{}:{}", c, c + 1) : fmt::format("{}:{}:{}", c, c + 1, c + 2);
    g += fmt::format("{}datafile using {} with {} title {}", i ? ", \\\n     " : "", cols, with_clause(s),
                     quoted(s.label));
  }
  return g + "\n" + undo;
}

// A series' column name: its label up to the first '(', ',' or '=' (the values that follow change from run
// to run), lower case, other characters as '_'; "series_i" when nothing is left; a repeated name gets _2,
// _3, ... Three columns each: NAME_x, NAME_y, NAME_err.
std::vector<std::string> column_names(const std::vector<const PlotSeries*>& all) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::string& label = all[i]->label;
    std::string n;
    for (char c : label.substr(0, label.find_first_of("(,="))) {
      const bool word = std::isalnum(static_cast<unsigned char>(c)) != 0;
      if (word)
        n += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      else if (!n.empty() && n.back() != '_')
        n += '_';
    }
    while (!n.empty() && n.back() == '_') n.pop_back();
    if (n.empty() || std::isdigit(static_cast<unsigned char>(n.front())) != 0)
      n = fmt::format("series_{}", i);
    std::string unique = n;
    for (int k = 2; std::find(names.begin(), names.end(), unique) != names.end(); ++k)
      unique = fmt::format("{}_{}", n, k);
    names.push_back(unique);
  }
  return names;
}

}  // namespace

std::vector<std::filesystem::path> write_figure(const std::filesystem::path& dir, const std::string& stem,
                                                const FigureSpec& f) {
  std::vector<const PlotSeries*> all;
  for (const PlotSeries& s : f.main.series) all.push_back(&s);
  if (f.residual)
    for (const PlotSeries& s : f.residual->series) all.push_back(&s);
  if (f.inset)
    for (const PlotSeries& s : f.inset->series) all.push_back(&s);

  // The CSV is plain: a header row of named columns, then the data (nan = none), so that any CSV reader takes
  // it as it is. What made it (the comments) and what each column pair is are in the script beside it.
  const std::vector<std::string> names = column_names(all);
  std::string csv;
  for (std::size_t i = 0; i < all.size(); ++i)
    csv += fmt::format("{}{}_x,{}_y,{}_err", i ? "," : "", names[i], names[i], names[i]);
  csv += "\n";
  std::size_t rows = 0;
  for (const PlotSeries* s : all) rows = std::max(rows, s->x.size());
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t i = 0; i < all.size(); ++i) {
      const PlotSeries& s = *all[i];
      const bool has = r < s.x.size() && r < s.y.size();
      csv += fmt::format("{}{},{},{}", i ? "," : "", has ? number(s.x[r]) : "nan",
                         has ? number(s.y[r]) : "nan", has && r < s.err.size() ? number(s.err[r]) : "nan");
    }
    csv += "\n";
  }

  std::string gp;
  for (const std::string& c : f.comments) gp += "# " + c + "\n";
  gp += fmt::format("# Remake {0}.png: `gnuplot {0}.gp` in this directory (restyle freely).\n", stem);
  gp += fmt::format("if (!exists('outfile')) outfile = '{}.png'\n", stem);
  gp +=
      fmt::format("# {}.csv: a header row, then three columns per series (x, y, error; nan = none):\n", stem);
  for (std::size_t i = 0; i < all.size(); ++i)
    gp += fmt::format("#   {}_x, {}_y, {}_err (columns {}-{}): {}\n", names[i], names[i], names[i], 3 * i + 1,
                      3 * i + 3, all[i]->label);
  gp += fmt::format("datafile = '{}.csv'\n", stem);
  gp += "set datafile separator comma\nset datafile missing 'nan'\nset datafile columnheaders\n";
  gp += fmt::format("set terminal pngcairo size {},{} noenhanced font 'sans,11'\n", f.width, f.height);
  gp += "set output outfile\nset grid\n";
  gp += "set multiplot title " + quoted(f.title) + "\n";
  // The inset is drawn as a strip below the main panel, so that it never hides data; the residuals right
  // under the main panel, sharing its x range.
  if (!f.residual) {
    gp += f.inset ? "set origin 0,0.34\nset size 1,0.62\n" : "set origin 0,0\nset size 1,0.96\n";
    gp += panel_commands(f.main, 0);
  } else {
    const double inset_h = f.inset ? 0.28 : 0.0, residual_h = 0.22;
    gp += "set lmargin 12\nset rmargin 4\n";  // the panels' x axes line up
    gp += fmt::format("set origin 0,{:.2f}\nset size 1,{:.2f}\n", inset_h + residual_h,
                      0.96 - inset_h - residual_h);
    gp += panel_commands(f.main, 0);
    PlotPanel residual = *f.residual;  // on the main panel's x range
    residual.extra =
        "set xrange [GPVAL_X_MIN:GPVAL_X_MAX]" + (residual.extra.empty() ? "" : "\n" + residual.extra);
    gp += fmt::format("set origin 0,{:.2f}\nset size 1,{:.2f}\n", inset_h, residual_h);
    gp += panel_commands(residual, f.main.series.size());
  }
  if (f.inset) {
    const std::size_t before = f.main.series.size() + (f.residual ? f.residual->series.size() : 0);
    gp += f.residual ? "set origin 0,0\nset size 1,0.28\n" : "set origin 0,0\nset size 1,0.34\n";
    gp += panel_commands(*f.inset, before);
  }
  gp += "unset multiplot\nset output\n";

  const std::filesystem::path csv_path = dir / (stem + ".csv"), gp_path = dir / (stem + ".gp"),
                              png_path = dir / (stem + ".png");
  write_file_atomically(csv_path, csv);
  write_file_atomically(gp_path, gp);
  produce_file_atomically(png_path, [&](const std::filesystem::path& tmp) {
    // gnuplot runs in DIR (the script reads STEM.csv from there): absolute paths for what it writes.
    const std::filesystem::path tmp_abs = std::filesystem::absolute(tmp);
    const std::string log = tmp_abs.string() + ".log";
    {
      // "|| true": a failed figure is told by its missing file and the log (issue 17 item 18).
      Gnuplot g(fmt::format("cd {} && {} -e {} {} 2>{} || true", shell_quoted(dir.string()), SILOFILL_GNUPLOT,
                            shell_quoted("outfile=" + quoted(tmp_abs.string())),
                            shell_quoted(gp_path.filename().string()), shell_quoted(log)));
    }
    std::ifstream in(log);
    const std::string messages((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::filesystem::remove(log);
    std::error_code ec;
    if (!std::filesystem::exists(tmp, ec) || std::filesystem::file_size(tmp, ec) == 0)
      throw OutputError("gnuplot produced no plot for " + png_path.string() +
                        (messages.empty() ? "" : ": " + messages));
  });
  return {csv_path, gp_path, png_path};
}

}  // namespace silofill::compare
