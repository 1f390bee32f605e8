// The products of `silofill sweep` (sweep_results.hpp): summary.csv, sweep.png, r.png, validity.png and
// report.md, all from the points' summary.json files.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "run_support.hpp"
#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/plot_profiles.hpp"
#include "silofill/compare/profile_table.hpp"
#include "silofill/compare/trend_fit.hpp"
#include "silofill/study/output_header.hpp"
#include "silofill/study/support.hpp"
#include "sweep_results.hpp"

namespace silofill::study {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<std::string> kHeadline{"r", "theta_rep_deg", "theta_outer_slope_deg", "gamma", "v0", "a"};

// The points of each series, in order of first appearance.
std::vector<std::pair<std::string, std::vector<std::size_t>>> series_of(const SweepResults& c) {
  std::vector<std::pair<std::string, std::vector<std::size_t>>> out;
  for (std::size_t k = 0; k < c.series.size(); ++k) {
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& s) { return s.first == c.series[k]; });
    if (it == out.end()) {
      out.push_back({c.series[k], {}});
      it = out.end() - 1;
    }
    it->second.push_back(k);
  }
  for (auto& s : out)  // along x
    std::stable_sort(s.second.begin(), s.second.end(),
                     [&](std::size_t a, std::size_t b) { return c.x[a] < c.x[b]; });
  return out;
}

double value(const SweepResults& c, const std::string& q, std::size_t k) {
  const auto it = c.values.find(q);
  return it == c.values.end() ? kNaN : it->second[k];
}

// "v ± e" with the quantity's error where it has one; "—" where v is undefined.
std::string pm(const SweepResults& c, const std::string& q, std::size_t k, int digits) {
  const double v = value(c, q, k), e = value(c, q + "_err", k);
  if (!std::isfinite(v)) return "—";
  return std::isfinite(e) ? fmt::format("{:.{}f} ± {:.{}f}", v, digits, e, digits)
                          : fmt::format("{:.{}f}", v, digits);
}

compare::Series series_line(const SweepResults& c, const std::string& q, const std::string& label,
                            const std::vector<std::size_t>& ks) {
  const bool err = c.values.count(q + "_err") > 0;
  compare::Series s{
      label.empty() ? q : label, {}, {}, err ? "yerrorlines pt 7 lw 2" : "linespoints pt 7 lw 2"};
  if (err) s.more.emplace_back();
  for (std::size_t k : ks) {
    s.x.push_back(c.x[k]);
    s.y.push_back(value(c, q, k));
    if (err) s.more[0].push_back(std::isfinite(value(c, q + "_err", k)) ? value(c, q + "_err", k) : 0.0);
  }
  return s;
}

void write_summary_csv(const fs::path& dir, const std::string& command_line, const SweepSpec& spec,
                       const std::vector<SweepPoint>& points, const SweepResults& c) {
  compare::ProfileTable t;
  t.comments = provenance_lines(result_relevant_command_line(command_line));
  t.comments.push_back(fmt::format("sweep '{}' ({}): {} points; scene {}; set {}; bootstrap {}; against {}",
                                   spec.name, spec.file.string(), points.size(),
                                   spec.scene ? spec.scene->string() : "<run default: mixture-small>",
                                   fmt::join(spec.set, " "), spec.bootstrap, spec.against));
  t.comments.push_back(
      "one row per point (DIR/pNNNN/): the swept values and the numbers of its summary.json; NaN where the "
      "point failed or the number is undefined. psi = theta_up - theta_dn (rad), q_ratio = Q_dn/Q_up; "
      "r_closure_A = gamma psi L/Q with the point's fitted gamma; r_spread = the relative spread of the "
      "segment "
      "exponents r_seg0.. (tau/r_segment_mean, docs/sweeps.md), r_constant_p the chi2 p-value of one r");
  std::string windows;
  for (std::size_t s = 0; s < c.segments.size(); ++s)
    windows += fmt::format("{}r_seg{}: x/L in [{:.4f}, {:.4f}]", s ? "; " : "", s, c.segments[s].first,
                           c.segments[s].second);
  if (!windows.empty()) t.comments.push_back(windows);
  std::vector<double> index(c.index.begin(), c.index.end());
  t.add_column("point", index);
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    std::vector<double> v;
    for (const SweepPoint& p : points) v.push_back(spec.axes[a].numbers[static_cast<std::size_t>(p.at[a])]);
    t.add_column(spec.axes[a].key(), v);
  }
  std::vector<std::string> columns{"psi", "q_ratio"};
  for (const std::string& q : kHeadline) columns.insert(columns.end(), {q, q + "_err"});
  for (const char* q :
       {"r_closure_A", "r_closure_A_err", "r_range_lo", "r_range_hi", "r_range_fraction", "r_spread",
        "r_spread_err", "r_constant_p", "r_segment_mean", "collisions_per_grain", "friction_stops_per_grain"})
    columns.emplace_back(q);
  for (std::size_t s = 0; s < c.segments.size(); ++s)
    columns.insert(columns.end(), {fmt::format("r_seg{}", s), fmt::format("r_seg{}_err", s)});
  for (const std::string& q : columns) t.add_column(q, c.values.at(q));
  t.add_text_column("status", c.status);
  compare::write_csv(dir / "summary.csv", t);
}

void plot_everything(const fs::path& dir, const SweepSpec& spec, const SweepResults& c) {
  compare::Figure fig;
  fig.title = fmt::format("silofill sweep '{}': against {}", spec.name, c.x_label);
  fig.columns = 3;
  fig.width = 1800;
  fig.height = 1700;
  for (const char* q :
       {"r", "r_closure_A", "r_spread", "r_range_fraction", "theta_rep_deg", "theta_outer_slope_deg", "gamma",
        "v0", "a", "collisions_per_grain", "friction_stops_per_grain"}) {
    compare::Panel panel{q, c.x_label, q, {}};
    // One key, in the first panel, below it (the series' colours are the same in every panel).
    panel.key = fig.panels.empty() ? "below font ',9'" : "off";
    for (const auto& [label, ks] : series_of(c)) panel.series.push_back(series_line(c, q, label, ks));
    fig.panels.push_back(panel);
  }
  compare::plot_png(dir / "sweep.png", fig);
}

// r against x with the trend fits, per series. Returns the report's section.
// One series' trend fits of r against x: their lines (and the power law's curve) on the panel in colour n,
// and the table of the fits with Akaike's choice and the tests. Throws what compare::fit_trend throws.
std::string r_trend(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& s,
                    int n, compare::Panel& panel) {
  std::string md;
  const compare::TrendFits t = compare::fit_trend(x, y, s);
  double x_hi = 0;  // the largest x of a point the fits used
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(s[i]) && s[i] > 0)
      x_hi = std::max(x_hi, x[i]);
  const double b = t.proportional.parameters(0), a = t.line.parameters(0), bl = t.line.parameters(1);
  panel.series.push_back(
      {fmt::format("r = {:.3g} x", b), {0, x_hi}, {0, b * x_hi}, fmt::format("lines dt 2 lw 2 lc {}", n)});
  panel.series.push_back({fmt::format("r = {:.3g} {} {:.3g} x", a, bl < 0 ? "-" : "+", std::abs(bl)),
                          {0, x_hi},
                          {a, a + bl * x_hi},
                          fmt::format("lines lw 2 lc {}", n)});
  md += "| model | parameters | χ²/dof | p | ΔAIC |\n|---|---|---|---|---|\n";
  auto row = [&](const char* name, const compare::FitResult& f, std::size_t r) {
    std::string params;
    for (int i = 0; i < f.k; ++i)
      params += fmt::format("{}{} = {:.4g} ± {:.2g}", i ? ", " : "", f.names[static_cast<std::size_t>(i)],
                            f.parameters(i), f.error(i));
    md += fmt::format("| {} | {} | {:.3g} | {:.3g} | {:.3g} |\n", name, params, f.chi2_per_dof(), f.p_value(),
                      t.table.rows[r].delta_aic);
  };
  row("constant r = c", t.constant, 0);
  row("proportional r = b x", t.proportional, 1);
  row("line r = a + b x", t.line, 2);
  if (t.power_fitted) {
    row("power law r = c x^alpha", t.power, 3);
    compare::Series curve{fmt::format("r = {:.3g} x^{:.3g}", t.power.parameters(0), t.power.parameters(1)),
                          {},
                          {},
                          fmt::format("lines dt 3 lw 2 lc {}", n)};
    for (int i = 1; i <= 60; ++i) {
      const double xi = x_hi * i / 60.0;
      curve.x.push_back(xi);
      curve.y.push_back(t.power.parameters(0) * std::pow(xi, t.power.parameters(1)));
    }
    panel.series.push_back(curve);
  } else {
    md += fmt::format("| power law r = c x^alpha | — (not fitted: {}) | | | |\n", t.table.rows[3].note);
  }
  md += fmt::format("\nAkaike's choice: {}. ", t.table.verdict());
  md += fmt::format("At the 1 % level, r ∝ x {} (p = {:.3g}) and r independent of x {} (p = {:.3g}).",
                    t.proportional.p_value() >= 0.01 ? "is not rejected" : "is rejected",
                    t.proportional.p_value(),
                    t.constant.p_value() >= 0.01 ? "is not rejected" : "is rejected", t.constant.p_value());
  if (t.power_fitted)
    md += fmt::format(" The power law has α = {:.3f} ± {:.3f} (p = {:.3g}).", t.power.parameters(1),
                      t.power.error(1), t.power.p_value());
  md += "\n\n";
  return md;
}

// One series' r beside closure A's prediction from its own fitted gamma.
std::string r_closure_a_table(const SweepResults& c, const std::vector<std::size_t>& ks) {
  std::string md;
  md += fmt::format("| {} | r | closure A's γψL/Q | ratio |\n|---|---|---|---|\n", c.x_label);
  for (std::size_t k : ks) {
    const double r = value(c, "r", k), ra = value(c, "r_closure_A", k);
    md += fmt::format("| {:.4g} | {} | {} | {} |\n", c.x[k], pm(c, "r", k, 3), pm(c, "r_closure_A", k, 3),
                      std::isfinite(ra / r) ? fmt::format("{:.2f}", ra / r) : "—");
  }
  return md;
}

std::string r_section(const fs::path& dir, const SweepSpec& spec, const SweepResults& c) {
  compare::Figure fig;
  fig.title = fmt::format("silofill sweep '{}': r against {}", spec.name, c.x_label);
  fig.columns = 1;
  fig.width = 1100;
  fig.height = 800;
  compare::Panel panel{
      "points: r with its bootstrap error; lines: the weighted fits r = b x, r = a + b x and r = c x^alpha",
      c.x_label,
      "r",
      {}};
  panel.extra = "set xrange [0:*]\nset yrange [0:*]";
  std::string md = fmt::format("## r against {}\n\n![r](r.png)\n\n", c.x_label);
  int n = 0;
  for (const auto& [label, ks] : series_of(c)) {
    ++n;
    compare::Series pts = series_line(c, "r", label.empty() ? "r" : label, ks);
    pts.style = fmt::format("yerrorbars pt 7 ps 1.3 lc {}", n);
    panel.series.push_back(pts);
    std::vector<double> x, y, s;
    for (std::size_t k : ks) {
      x.push_back(c.x[k]);
      y.push_back(value(c, "r", k));
      s.push_back(value(c, "r_err", k));
    }
    md += fmt::format("**{}** ({} points)\n\n", label.empty() ? "all points" : label, ks.size());
    try {
      md += r_trend(x, y, s, n, panel);
    } catch (const std::exception& ex) {
      md += fmt::format("No trend fit: {}.\n\n", ex.what());
    }
    md += r_closure_a_table(c, ks);
    md += "\n";
  }
  fig.panels.push_back(panel);
  compare::plot_png(dir / "r.png", fig);
  return md;
}

// The validity map: per series, the segment exponents relative to their mean over (x, x/L), and the relative
// spread against x. Returns the report's section; empty (and no figure) when no point has segments.
using Series = std::pair<std::string, std::vector<std::size_t>>;  // a series' label and its points

// A logarithmic x when the values are positive and span a factor of 20 or more (Q_dn/Q_up from 0.2 to 5);
// then its tics at the points' own values (a decade's tics would label one or two of them). x_tics: empty,
// or the gnuplot lines that set them.
bool validity_log_x(const SweepResults& c, std::string& x_tics) {
  const bool log_x =
      std::all_of(c.x.begin(), c.x.end(), [](double v) { return v > 0; }) &&
      *std::max_element(c.x.begin(), c.x.end()) >= 20 * *std::min_element(c.x.begin(), c.x.end());
  if (log_x) {
    std::vector<double> xs;
    for (double v : c.x)
      if (std::isfinite(v) && std::find(xs.begin(), xs.end(), v) == xs.end()) xs.push_back(v);
    std::sort(xs.begin(), xs.end());
    for (double v : xs) x_tics += fmt::format("{}'{:.3g}' {}", x_tics.empty() ? "" : ", ", v, v);
    x_tics = "\nset xtics (" + x_tics + ") font ',8'";
  }
  return log_x;
}

// The map of one series: r_k over the mean r of its point, a cell per point and segment.
compare::Panel validity_heat_panel(const SweepResults& c, const std::string& label,
                                   const std::vector<std::size_t>& ks, bool log_x,
                                   const std::string& x_tics) {
  compare::Panel heat{fmt::format("r_k / mean r over the segments{}{}", label.empty() ? "" : ": ", label),
                      c.x_label,
                      "x/L (segment centre)",
                      {}};
  heat.log_y = true;
  heat.log_x = log_x;
  heat.key = "off";
  // One cell per point and segment: x from halfway to the neighbouring points (the series is sorted
  // along x), y the segment's edges.
  compare::Series cells{"", {}, {}, "boxxyerror fs solid 1.0 noborder fc palette"};
  cells.more.resize(5);
  std::string labels;
  for (std::size_t i = 0; i < ks.size(); ++i) {
    const std::size_t k = ks[i];
    const double left = i > 0 ? c.x[ks[i - 1]] : kNaN, right = i + 1 < ks.size() ? c.x[ks[i + 1]] : kNaN;
    // In ln x on a logarithmic axis.
    auto u = [&](double v) { return log_x ? std::log(v) : v; };
    auto back = [&](double v) { return log_x ? std::exp(v) : v; };
    double half_lo = std::isfinite(left) ? (u(c.x[k]) - u(left)) / 2 : kNaN;
    double half_hi = std::isfinite(right) ? (u(right) - u(c.x[k])) / 2 : kNaN;
    if (!std::isfinite(half_lo)) half_lo = std::isfinite(half_hi) ? half_hi : 0.5;
    if (!std::isfinite(half_hi)) half_hi = half_lo;
    for (std::size_t s = 0; s < c.segments.size(); ++s) {
      const double y = std::sqrt(c.segments[s].first * c.segments[s].second);
      const double ratio = value(c, fmt::format("r_seg{}", s), k) / value(c, "r_segment_mean", k);
      cells.x.push_back(c.x[k]);
      cells.y.push_back(y);
      const double row[] = {back(u(c.x[k]) - half_lo), back(u(c.x[k]) + half_hi), c.segments[s].first,
                            c.segments[s].second, ratio};
      for (std::size_t col = 0; col < 5; ++col) cells.more[col].push_back(row[col]);
      if (std::isfinite(ratio) && std::isfinite(c.x[k]))
        labels += fmt::format("set label '{:.2f}' at {},{} center front font ',9'\n", ratio, c.x[k], y);
    }
  }
  heat.series.push_back(cells);
  heat.extra =
      "set palette defined (0.4 '#2166ac', 1 '#f7f7f7', 1.6 '#b2182b')\nset cbrange [0.4:1.6]" + x_tics +
      "\n" +
      fmt::format("set colorbox\nset yrange [{}:{}]\nset ytics ({})\n", c.segments.front().first,
                  c.segments.back().second,
                  [&] {
                    std::string t =
                        fmt::format("'{:.2f}' {}", c.segments.front().first, c.segments.front().first);
                    for (const auto& g : c.segments) t += fmt::format(", '{:.2f}' {}", g.second, g.second);
                    return t;
                  }()) +
      (cells.more[0].empty() ? std::string()
                             : fmt::format("set xrange [{}:{}]\n",
                                           *std::min_element(cells.more[0].begin(), cells.more[0].end()),
                                           *std::max_element(cells.more[1].begin(), cells.more[1].end()))) +
      labels;
  return heat;
}

// Does the spread move with x? The same trend fits as for r.
std::string validity_trends(const SweepResults& c, const std::vector<Series>& all) {
  std::string md;
  for (const auto& [label, ks] : all) {
    std::vector<double> x, y, e;
    for (std::size_t k : ks) {
      x.push_back(c.x[k]);
      y.push_back(value(c, "r_spread", k));
      e.push_back(value(c, "r_spread_err", k));
    }
    try {
      const compare::TrendFits t = compare::fit_trend(x, y, e);
      md += fmt::format(
          "- {}: τ/r̄ = {:.3f} ± {:.3f} on average (one value: χ²/dof = {:.3g}, p = {:.3g}); the line τ/r̄ = a "
          "+ b x "
          "has b = {:.3g} ± {:.2g}.\n",
          label.empty() ? "all points" : label, t.constant.parameters(0), t.constant.error(0),
          t.constant.chi2_per_dof(), t.constant.p_value(), t.line.parameters(1), t.line.error(1));
    } catch (const std::exception& ex) {
      md += fmt::format("- {}: no trend fit of the spread: {}.\n", label.empty() ? "all points" : label,
                        ex.what());
    }
  }
  return md;
}

std::string validity_table(const SweepResults& c, const std::vector<Series>& all) {
  std::string md;
  md += fmt::format("\n| {} | series | τ/r̄ | p (one r) |", c.x_label);
  for (std::size_t s = 0; s < c.segments.size(); ++s)
    md += fmt::format(" r_{} [{:.2f}, {:.2f}] L |", s, c.segments[s].first, c.segments[s].second);
  md += "\n|---|---|---|---|";
  for (std::size_t s = 0; s < c.segments.size(); ++s) md += "---|";
  md += "\n";
  for (const auto& [label, ks] : all)
    for (std::size_t k : ks) {
      md += fmt::format("| {:.4g} | {} | {} | {:.2g} |", c.x[k], label.empty() ? "—" : label,
                        pm(c, "r_spread", k, 3), value(c, "r_constant_p", k));
      for (std::size_t s = 0; s < c.segments.size(); ++s)
        md += fmt::format(" {} |", pm(c, fmt::format("r_seg{}", s), k, 3));
      md += "\n";
    }
  return md;
}

std::string validity_section(const fs::path& dir, const SweepSpec& spec, const SweepResults& c) {
  if (c.segments.empty()) return "";
  const auto all = series_of(c);
  std::string x_tics;
  const bool log_x = validity_log_x(c, x_tics);
  compare::Figure fig;
  fig.title = fmt::format("silofill sweep '{}': is r(x) constant? (the validity map)", spec.name);
  fig.columns = static_cast<int>(std::min<std::size_t>(all.size() + 1, 3));
  fig.width = 650 * fig.columns;
  fig.height = 560 * static_cast<int>((all.size() + 1 + fig.columns - 1) / fig.columns);
  for (const auto& [label, ks] : all) fig.panels.push_back(validity_heat_panel(c, label, ks, log_x, x_tics));
  compare::Panel spread{
      "relative spread of the segment exponents (0: r(x) constant)", c.x_label, "tau / mean r", {}};
  spread.key = "top right";
  spread.extra = "set yrange [0:*]\nset offsets graph 0.05, graph 0.05, 0, 0" + x_tics;
  spread.log_x = log_x;
  for (const auto& [label, ks] : all)
    spread.series.push_back(series_line(c, "r_spread", label.empty() ? "tau/mean r" : label, ks));
  fig.panels.push_back(spread);
  compare::plot_png(dir / "validity.png", fig);
  std::string md =
      "## Is r(x) constant? The validity map\n\n![validity](validity.png)\n\n"
      "Each point's window [0.1 L, 0.9 L] is cut into segments of equal width in ln x, and each segment has "
      "its "
      "own exponent r_k (the slope of ln(R_up/R_dn) against ln x there). The map shows r_k over their mean: "
      "white where r(x) equals its mean, red above, blue below. The relative spread τ/r̄ is the scatter of "
      "the "
      "r_k beyond their errors (DerSimonian–Laird): it estimates how far r(x) is from constant and, unlike "
      "the "
      "automatic r range, does not shrink as the ensemble grows (docs/sweeps.md).\n\n";
  md += validity_trends(c, all);
  md += validity_table(c, all);
  return md + "\n";
}

std::string points_section(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                           const SweepResults& c) {
  std::string md = "## Points\n\n![sweep](sweep.png)\n\n| point |";
  for (const SweepAxis& a : spec.axes) md += fmt::format(" {} |", fmt::join(a.keys, ", "));
  md += " status | r | r of closure A (γψL/Q) | r range / L | τ/r̄ | theta_rep (deg) | v0 |\n|---|";
  for (std::size_t a = 0; a < spec.axes.size(); ++a) md += "---|";
  md += "---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < points.size(); ++k) {
    md += fmt::format("| [p{:04d}](p{:04d}/report.md) |", points[k].index, points[k].index);
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      md += fmt::format(" {} |",
                        fmt::join(spec.axes[a].values[static_cast<std::size_t>(points[k].at[a])], ", "));
    const double frac = value(c, "r_range_fraction", k);
    md += fmt::format(" {} | {} | {} | {} | {} | {} | {} |\n", c.status[k], pm(c, "r", k, 3),
                      pm(c, "r_closure_A", k, 3), std::isfinite(frac) ? fmt::format("{:.2f}", frac) : "—",
                      pm(c, "r_spread", k, 3), pm(c, "theta_rep_deg", k, 1), pm(c, "v0", k, 3));
  }
  return md;
}

}  // namespace

void write_sweep_products(const fs::path& dir, const std::string& command_line, const SweepSpec& spec,
                          const std::vector<SweepPoint>& points, std::ostream& out) {
  const SweepResults c = collect_sweep(dir, spec, points);
  write_summary_csv(dir, command_line, spec, points, c);
  plot_everything(dir, spec, c);
  std::string md = fmt::format(
      "# silofill sweep '{}'\n\n{}\n\n- command: `{}`\n- sweep file: {}\n- points: {}\n\n", spec.name,
      spec.description, result_relevant_command_line(command_line), spec.file.string(), points.size());
  md += r_section(dir, spec, c);
  const std::string validity = validity_section(dir, spec, c);
  md += validity + points_section(spec, points, c);
  compare::write_file_atomically(dir / "report.md", md);
  for (const char* f : {"summary.csv", "sweep.png", "r.png", "validity.png", "report.md"})
    if (std::string(f) != "validity.png" || !validity.empty())
      fmt::print(out, "  wrote {}\n", (dir / f).string());
}

}  // namespace silofill::study
