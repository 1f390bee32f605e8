#include "bench_lattice_figure.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace silofill::study {
namespace {

using compare::ErrorLaw;
using compare::Measurement;

// Quantity k's standard error against lattice wall time, with the fitted law and each systematic's level.
compare::Panel error_panel(const BenchResults& r, std::size_t k) {
  compare::Panel panel{r.names[k], "lattice wall time (s)", r.names[k] + " standard error", {}};
  panel.log_x = panel.log_y = true;
  panel.key = "bottom left";
  compare::Series m{"ensemble size (4 ... " + std::to_string(r.max_members) + " members)",
                    seconds_of(r.by_members), column(r.by_members, k, true), "linespoints pt 7 lw 2"};
  compare::Series l{"run length (" + std::to_string(r.length_members) + " members)", seconds_of(r.by_length),
                    column(r.by_length, k, true), "linespoints pt 5 lw 2"};
  panel.series = {m, l};
  double t_hi = r.by_members.back().seconds;
  for (const auto& row : r.shifts)
    if (std::isfinite(row[k].takeover_seconds)) t_hi = std::max(t_hi, std::min(row[k].takeover_seconds, 1e7));
  // The law is drawn from the earliest takeover (or the first point) to the latest.
  double t_lo = r.by_members.front().seconds;
  for (const auto& row : r.shifts)
    if (std::isfinite(row[k].takeover_seconds))
      t_lo = std::min(t_lo, std::max(row[k].takeover_seconds, 1e-3 * t_lo));
  const ErrorLaw& law = r.law_members[k];
  if (std::isfinite(law.coefficient))
    panel.series.push_back(
        {fmt::format("c/sqrt(t) (fitted slope {:.2f} +- {:.2f})", law.exponent.value, law.exponent.error),
         {t_lo, t_hi},
         {compare::law_error(law, t_lo), compare::law_error(law, t_hi)},
         "lines dt 2 lw 2 lc rgb 'black'"});
  for (std::size_t s = 0; s < r.shifts.size(); ++s) {
    const compare::SystematicShift& x = r.shifts[s][k];
    if (!std::isfinite(x.size) || !(x.size > 0)) continue;
    panel.series.push_back(
        {fmt::format("{}: {} {:.2g}", r.systematics[s].name, x.resolved ? "|shift|" : "|shift| <", x.size),
         {t_lo, t_hi},
         {x.size, x.size},
         x.resolved ? "lines lw 3" : "lines dt 3 lw 2"});
  }
  return panel;
}

// The values themselves: the statistical error shrinks about a value that stays put (ensemble size) or
// drifts (run length, or a systematic variant) — the drift is the systematic error.
compare::Panel value_panel(const BenchResults& r, std::size_t k) {
  compare::Panel panel{
      r.names[k] + " (lines: +- one standard error)", "lattice wall time (s)", r.names[k], {}};
  panel.log_x = true;
  panel.key = "top right";
  auto add = [&](const std::vector<BenchPoint>& pts, const std::string& label, const std::string& style) {
    std::vector<double> lo, hi;
    for (const BenchPoint& p : pts)
      lo.push_back(p.m[k].value - p.m[k].error), hi.push_back(p.m[k].value + p.m[k].error);
    panel.series.push_back({label, seconds_of(pts), column(pts, k, false), "linespoints " + style});
    panel.series.push_back({"", seconds_of(pts), lo, "lines dt 3 " + style.substr(style.find("lc"))});
    panel.series.push_back({"", seconds_of(pts), hi, "lines dt 3 " + style.substr(style.find("lc"))});
  };
  add(r.by_members, "ensemble size", "pt 7 lw 2 lc rgb '#1f77b4'");
  add(r.by_length, "run length", "pt 5 lw 2 lc rgb '#d62728'");
  const char* colours[] = {"'#2ca02c'", "'#9467bd'", "'#8c564b'", "'#e377c2'", "'#7f7f7f'"};
  for (std::size_t s = 0; s < r.shifted.size(); ++s) {
    const std::string colour = std::string("lc rgb ") + colours[s % 5];
    const Measurement& v = r.shifted[s].m[k];
    panel.series.push_back(
        {r.systematics[s].name, {r.shifted[s].seconds}, {v.value}, "points pt 9 ps 2 " + colour});
    panel.series.push_back({"",
                            {r.shifted[s].seconds, r.shifted[s].seconds},
                            {v.value - v.error, v.value + v.error},
                            "lines lw 2 " + colour});
  }
  return panel;
}

}  // namespace

compare::Figure bench_lattice_figure(const BenchResults& r) {
  compare::Figure fig;
  fig.title = fmt::format("silofill bench lattice: standard error against lattice wall time ({}, {} threads)",
                          r.scene.name, r.threads);
  fig.columns = static_cast<int>(r.names.size());
  fig.width = 700 * fig.columns;
  fig.height = 1300;
  for (std::size_t k = 0; k < r.names.size(); ++k) fig.panels.push_back(error_panel(r, k));
  for (std::size_t k = 0; k < r.names.size(); ++k) fig.panels.push_back(value_panel(r, k));
  return fig;
}

}  // namespace silofill::study
