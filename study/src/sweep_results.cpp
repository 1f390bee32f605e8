#include "sweep_results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "silofill/study/support.hpp"

namespace silofill::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<std::string> kHeadline{"r", "theta_rep_deg", "theta_outer_slope_deg", "gamma", "v0", "a"};

double number_at(const ordered_json* j, const std::string& key) {
  return j && j->contains(key) && (*j)[key].is_number() ? (*j)[key].get<double>() : kNaN;
}

}  // namespace

fs::path sweep_point_dir(const fs::path& dir, int index) { return dir / fmt::format("p{:04d}", index); }

namespace {

// The axis the sweep is plotted against (spec.axes.size() if it is a derived variable, psi or q_ratio).
std::size_t against_axis_of(const SweepSpec& spec) {
  std::size_t against_axis = spec.axes.size();
  for (std::size_t a = 0; a < spec.axes.size(); ++a)
    for (const std::string& k : spec.axes[a].keys)
      if (k == spec.against) against_axis = a;
  return against_axis;
}

// One point's numbers from its summary.json (NaN where it has none); its segments' r and error go to seg.
void collect_point(SweepResults& c, const ordered_json* summary,
                   std::vector<std::pair<double, double>>& seg) {
  auto put = [&](const std::string& key, double v) { c.values[key].push_back(v); };
  for (const std::string& q : kHeadline)
    for (const std::string& key : {q, q + "_err"}) put(key, number_at(summary, key));
  auto parameter = [&](const std::string& key) {
    if (!summary || !summary->contains("parameters") || !(*summary)["parameters"].contains(key)) return kNaN;
    try {
      return std::stod((*summary)["parameters"][key].get<std::string>());
    } catch (const std::exception&) {
      return kNaN;
    }
  };
  // Closure A's r = gamma psi L / Q from the point's own fitted gamma (R proportional to x) and its scene's
  // psi, L and Q: a prediction of r independent of r's own fit.
  const double psi = parameter("mixture.theta_up") - parameter("mixture.theta_dn");
  put("psi", psi);
  put("q_ratio", parameter("mixture.Q_dn") / parameter("mixture.Q_up"));
  const double scale = psi * parameter("silo.L") / parameter("silo.Q");
  put("r_closure_A", number_at(summary, "gamma") * scale);
  put("r_closure_A_err", number_at(summary, "gamma_err") * scale);
  // The automatic r range (where the power law passes its test) as a fraction of L.
  double lo = kNaN, hi = kNaN;
  if (summary && summary->contains("r_range") && (*summary)["r_range"].is_array() &&
      (*summary)["r_range"].size() == 2 && (*summary)["r_range"][0].is_number()) {
    lo = (*summary)["r_range"][0].get<double>();
    hi = (*summary)["r_range"][1].get<double>();
  }
  put("r_range_lo", lo);
  put("r_range_hi", hi);
  put("r_range_fraction", (hi - lo) / parameter("silo.L"));
  // The r(x) constancy: the relative spread and the segment exponents (run_constancy.hpp).
  const ordered_json* k = summary && summary->contains("r_constancy") && (*summary)["r_constancy"].is_object()
                              ? &(*summary)["r_constancy"]
                              : nullptr;
  put("r_spread", number_at(k, "relative_spread"));
  put("r_spread_err", number_at(k, "relative_spread_err"));
  put("r_constant_p", number_at(k, "p_value"));
  put("r_segment_mean", number_at(k, "mean"));
  const ordered_json* segs =
      k && k->contains("segments") && (*k)["segments"].is_array() ? &(*k)["segments"] : nullptr;
  for (std::size_t s = 0; segs && s < segs->size(); ++s) {
    const ordered_json& g = (*segs)[s];
    if (c.segments.size() <= s)
      c.segments.emplace_back(number_at(&g, "x_lo") / parameter("silo.L"),
                              number_at(&g, "x_hi") / parameter("silo.L"));
    seg.emplace_back(number_at(&g, "r"), number_at(&g, "r_err"));
  }
  // How often the restitution acts: mover-mover collisions and friction stops per injected grain.
  const ordered_json* ev =
      summary && summary->contains("events") && (*summary)["events"].contains("per_injected_grain")
          ? &(*summary)["events"]["per_injected_grain"]
          : nullptr;
  put("collisions_per_grain", number_at(ev, "collisions"));
  put("friction_stops_per_grain", number_at(ev, "friction_stops"));
}

// The axes that move x: for an axis key as x, that axis; otherwise an axis moves x when two points that
// differ only on it have different x.
std::vector<bool> axes_moving_x(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                                const SweepResults& c, std::size_t against_axis) {
  std::vector<bool> moves(spec.axes.size(), false);
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (a == against_axis) moves[a] = true;
    if (against_axis != spec.axes.size()) continue;
    for (std::size_t i = 0; i < points.size() && !moves[a]; ++i)
      for (std::size_t j = i + 1; j < points.size() && !moves[a]; ++j) {
        bool only_a = points[i].at[a] != points[j].at[a];
        for (std::size_t b = 0; b < spec.axes.size() && only_a; ++b)
          if (b != a && points[i].at[b] != points[j].at[b]) only_a = false;
        if (only_a && std::isfinite(c.x[i]) && std::isfinite(c.x[j]) && c.x[i] != c.x[j]) moves[a] = true;
      }
  }
  return moves;
}

}  // namespace

SweepResults collect_sweep(const fs::path& dir, const SweepSpec& spec,
                           const std::vector<SweepPoint>& points) {
  SweepResults c;
  const std::size_t against_axis = against_axis_of(spec);
  const bool by_index =
      against_axis < spec.axes.size() &&
      std::any_of(spec.axes[against_axis].numbers.begin(), spec.axes[against_axis].numbers.end(),
                  [](double v) { return std::isnan(v); });
  c.x_label = spec.against == "psi"       ? "psi = theta_up - theta_dn (rad)"
              : spec.against == "q_ratio" ? "Q_dn/Q_up"
              : by_index                  ? spec.against + " (value index)"
                                          : spec.against;
  std::vector<std::vector<std::pair<double, double>>> seg_r;  // per point: each segment's r and error
  for (const SweepPoint& p : points) {
    c.index.push_back(p.index);
    const auto status = read_json_file(sweep_point_dir(dir, p.index) / "status.json");
    c.status.push_back(status ? status->value("status", "missing") : "missing");
    const auto summary_file = c.status.back() == "done"
                                  ? read_json_file(sweep_point_dir(dir, p.index) / "summary.json")
                                  : std::nullopt;
    seg_r.emplace_back();
    collect_point(c, summary_file ? &*summary_file : nullptr, seg_r.back());
    // The sweep's x.
    if (spec.against == "psi")
      c.x.push_back(c.values["psi"].back());
    else if (spec.against == "q_ratio")
      c.x.push_back(c.values["q_ratio"].back());
    else if (by_index)
      c.x.push_back(static_cast<double>(p.at[against_axis]));
    else
      c.x.push_back(spec.axes[against_axis].numbers[static_cast<std::size_t>(p.at[against_axis])]);
  }
  for (std::size_t s = 0; s < c.segments.size(); ++s)
    for (const auto& point : seg_r) {
      c.values[fmt::format("r_seg{}", s)].push_back(s < point.size() ? point[s].first : kNaN);
      c.values[fmt::format("r_seg{}_err", s)].push_back(s < point.size() ? point[s].second : kNaN);
    }
  // The series: the values of the axes that do not move x.
  const std::vector<bool> moves = axes_moving_x(spec, points, c, against_axis);
  for (const SweepPoint& p : points) {
    std::string rest;
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      if (!moves[a])
        rest += fmt::format("{}{}", rest.empty() ? "" : ", ",
                            spec.axes[a].label(static_cast<std::size_t>(p.at[a])));
    c.series.push_back(rest);
  }
  return c;
}

}  // namespace silofill::study
