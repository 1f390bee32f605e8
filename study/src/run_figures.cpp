#include "run_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "silofill/compare/figure_files.hpp"
#include "silofill/compare/plot_profiles.hpp"
#include "silofill/compare/snapshot_image.hpp"
#include "silofill/compare/species_snapshot.hpp"
#include "silofill/lattice/geometry.hpp"
#include "silofill/lattice/snapshot.hpp"
#include "silofill/study/support.hpp"

namespace silofill::study {

using scene::Scene;

namespace {

namespace fs = std::filesystem;
using compare::FigureSpec;
using compare::PlotPanel;
using compare::PlotSeries;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kX = kFigureX;
const char* const kPoints = kFigurePoints;

// Linear interpolation of (xs, ys) at x (NaN outside).
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  for (std::size_t i = 1; i < xs.size(); ++i)
    if (x >= xs[i - 1] && x <= xs[i]) {
      const double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
      return ys[i - 1] + t * (ys[i] - ys[i - 1]);
    }
  return kNaN;
}

// What every figure is drawn from; provenance heads every figure's data and script.
struct RunFigures {
  const Scene& scene;
  const lattice::EnsembleProfiles& ensemble;
  const compare::Study& study;
  const std::vector<std::string>& provenance;
};

// fig2a (the pile of member 0) and, for a mixture, fig2b (its species).
std::vector<fs::path> write_snapshots(const fs::path& dir, const RunFigures& from, int columns,
                                      std::int64_t particles) {
  std::vector<fs::path> files;
  const lattice::EnsembleProfiles& e = from.ensemble;
  const std::string snap_title = fmt::format("{}: member 0 after {} particles", from.scene.name, particles);
  if (!e.members.front().snapshot.empty()) {
    compare::plot_snapshot(dir / "fig2a.png", e.members.front().snapshot, columns, snap_title);
    files.push_back(dir / "fig2a.png");
  }
  if (e.two_species && !e.members.front().species_snapshot.empty()) {
    compare::plot_png(dir / "fig2b.png", compare::species_snapshot_figure(e.members.front().species_snapshot,
                                                                          columns, snap_title, 6));
    files.push_back(dir / "fig2b.png");
  }
  return files;
}

// The paper's Fig. 3a inset: the R_t transform of each usable one-by-one R_t fit (none: no inset).
std::optional<PlotPanel> rt_transform_inset(const compare::OneSpeciesStudy& o) {
  PlotPanel inset{"R_t transform (Fig. 3a inset)", "x", "R_t", {}, "top left"};
  bool line = false;
  for (const compare::RtFormFit& r : o.rt) {
    if (!r.usable()) continue;
    inset.series.push_back({fmt::format("{} (lambda = {:.3g})", continuum::to_string(r.form), r.lambda.value),
                            r.x, r.R_t, r.R_t_err, "points pt 7 ps 0.4"});
    if (!line) {
      inset.series.push_back({"Q x/(v0 L)", r.x, r.R_t_line, {}, "lines lw 2 lc rgb 'black'"});
      line = true;
    }
  }
  if (inset.series.empty()) return std::nullopt;
  return inset;
}

// fig3a: R(x) with the linear fit and the continuum; inset: the R_t transform.
FigureSpec fig3a_spec(const RunFigures& from) {
  const Scene& scene = from.scene;
  const lattice::EnsembleProfiles& e = from.ensemble;
  const compare::Study& st = from.study;
  const compare::OneSpeciesStudy& o = from.study.one;
  const compare::ContinuumOverlay& ov = from.study.overlay;
  FigureSpec f;
  f.comments = from.provenance;
  f.title = fmt::format("{}: rolling layer R(x) (paper Fig. 3a), {} members", scene.name, st.members);
  f.main = {"R(x): lattice, fit R = b x on the profile window, continuum (Newton) with the fitted parameters",
            kX,
            "R (rolling particles per column)",
            {},
            "top left"};
  f.main.series.push_back({"lattice (mean +- standard error)", e.x, e.R, e.R_err, kPoints});
  if (o.linearity.proportional.points > 0) {
    const double b = o.linearity.proportional.parameters(0);
    f.main.series.push_back({fmt::format("fit R = b x, b = {:.4g}, chi2/dof = {:.3g}", b,
                                         o.linearity.proportional.chi2_per_dof()),
                             {o.x_lo, o.x_hi},
                             {b * o.x_lo, b * o.x_hi},
                             {},
                             "lines lw 2 lc rgb '#1f77b4'"});
  }
  if (ov.ok)
    f.main.series.push_back({"continuum (Newton, fitted parameters)",
                             ov.profiles.x,
                             ov.profiles.R,
                             {},
                             "lines lw 2 dt 2 lc rgb '#d62728'"});
  f.inset = rt_transform_inset(o);
  return f;
}

// fig3b: h(x).
FigureSpec fig3b_spec(const RunFigures& from) {
  const Scene& scene = from.scene;
  const lattice::EnsembleProfiles& e = from.ensemble;
  const compare::OneSpeciesStudy& o = from.study.one;
  const compare::ContinuumOverlay& ov = from.study.overlay;
  FigureSpec f;
  f.comments = from.provenance;
  f.title = fmt::format("{}: pile height h(x) (paper Fig. 3b)", scene.name);
  f.main = {"h(x), mean over the columns subtracted", kX, "h (lattice constants)", {}, "top left"};
  f.main.series.push_back({"lattice (mean +- standard error)", e.x, e.h, e.h_err, kPoints});
  if (ov.ok) {
    std::vector<double> hc;
    double mean = 0;
    int n = 0;
    for (double x : e.x) {
      hc.push_back(interpolate(ov.profiles.x, ov.profiles.h, x));
      if (std::isfinite(hc.back())) {
        mean += hc.back();
        ++n;
      }
    }
    for (double& v : hc) v -= n ? mean / n : 0.0;
    f.main.series.push_back(
        {"continuum (Newton, fitted parameters)", e.x, hc, {}, "lines lw 2 dt 2 lc rgb '#d62728'"});
  }
  if (o.outer.fit.points > 0) {
    std::vector<double> theta_deg, theta_err, fx, fy;
    for (std::size_t i = 0; i < e.x.size(); ++i) {
      theta_deg.push_back(degrees(e.theta[i]));
      theta_err.push_back(degrees(e.theta_err[i]));
    }
    PlotPanel inset{
        "theta(x) and theta_rep - c/x on the outer region", "x", "theta (degrees)", {}, "bottom right"};
    inset.series.push_back({"lattice", e.x, theta_deg, theta_err, "points pt 7 ps 0.3"});
    for (double x = o.outer_lo; x <= o.outer_hi + 1e-9; x += (o.outer_hi - o.outer_lo) / 40) {
      fx.push_back(x);
      fy.push_back(degrees(o.outer.theta_rep.value - o.outer.c.value / x));
    }
    inset.series.push_back({fmt::format("fit, theta_rep = {:.2f} deg", degrees(o.outer.theta_rep.value)),
                            fx,
                            fy,
                            {},
                            "lines lw 2 lc rgb 'black'"});
    f.inset = inset;
  }
  return f;
}

// fig4a: R_up, R_dn, R with the fits; inset: J = v_up R_up + v_dn R_dn and R against b x.
FigureSpec fig4a_spec(const RunFigures& from) {
  const Scene& scene = from.scene;
  const lattice::EnsembleProfiles& e = from.ensemble;
  const compare::Study& st = from.study;
  const compare::MixtureStudy& m = from.study.mix;
  const lattice::SpeciesProfiles& sp = from.ensemble.species;
  FigureSpec f;
  f.comments = from.provenance;
  f.title = fmt::format("{}: rolling layer per species (paper Fig. 4a)", scene.name);
  f.main = {"R_a(x); lines: R_up = R f and R_dn = R (1 - f), f from the closure-A fit, on the r range",
            kX,
            "R (rolling particles per column)",
            {},
            "top left"};
  f.main.series.push_back({"R (all)", e.x, e.R, e.R_err, "points pt 7 ps 0.6 lc rgb 'black'"});
  f.main.series.push_back(
      {"R_up (sticky)", e.x, sp.R_up, sp.R_up_err, "points pt 5 ps 0.6 lc rgb '#d62728'"});
  f.main.series.push_back(
      {"R_dn (slippery)", e.x, sp.R_dn, sp.R_dn_err, "points pt 9 ps 0.6 lc rgb '#1f77b4'"});
  if (m.ok && m.flux_ok) {
    // The composition model on the r range: R_up = R f, R_dn = R (1 - f), f from the closure-A fit.
    const double a = m.exponent.global.parameters(0), r = m.exponent.global.parameters(1);
    std::vector<double> xs, Ru, Rd;
    for (std::size_t i = 0; i < e.x.size(); ++i) {
      const double x = e.x[i];
      if (x < m.exponent.range.x_lo || x > m.exponent.range.x_hi) continue;
      const double fu = 1 / (1 + std::exp(-(a + r * std::log(x / st.L))));
      xs.push_back(x);
      Ru.push_back(e.R[i] * fu);
      Rd.push_back(e.R[i] * (1 - fu));
    }
    f.main.series.push_back({fmt::format("R f, logit f = a + r ln(x/L), r = {:.3g}", r),
                             xs,
                             Ru,
                             {},
                             "lines lw 2 lc rgb '#d62728'"});
    f.main.series.push_back({"R (1 - f)", xs, Rd, {}, "lines lw 2 lc rgb '#1f77b4'"});
    PlotPanel inset{"relative deviation from b x (Fig. 4a inset)", "x", "(y - b x)/(b x)", {}, "top right"};
    inset.series.push_back(
        {fmt::format("v_up R_up + v_dn R_dn (chi2/dof {:.3g})", m.flux_linearity.proportional.chi2_per_dof()),
         m.flux_linearity.proportional_deviation.x, m.flux_linearity.proportional_deviation.relative,
         m.flux_linearity.proportional_deviation.relative_err, "points pt 7 ps 0.4 lc rgb '#2ca02c'"});
    inset.series.push_back(
        {fmt::format("R (chi2/dof {:.3g})", m.R_linearity.proportional.chi2_per_dof()),
         m.R_linearity.proportional_deviation.x, m.R_linearity.proportional_deviation.relative,
         m.R_linearity.proportional_deviation.relative_err, "points pt 6 ps 0.4 lc rgb 'black'"});
    f.inset = inset;
  }
  return f;
}

// fig4b: Phi_dn measured and predicted from r.
FigureSpec fig4b_spec(const RunFigures& from) {
  const Scene& scene = from.scene;
  const lattice::EnsembleProfiles& e = from.ensemble;
  const compare::ContinuumOverlay& ov = from.study.overlay;
  const compare::MixtureStudy& m = from.study.mix;
  const lattice::SpeciesProfiles& sp = from.ensemble.species;
  FigureSpec f;
  f.comments = from.provenance;
  f.title = fmt::format("{}: composition of the deposit (paper Fig. 4b)", scene.name);
  f.main = {
      "Phi_dn(x): lattice; from r on the r range: Eq. 7 with the measured R_up/R, and Eqs. 4-7 "
      "(fitted logit f(L), +-1 sigma_r)",
      kX,
      "Phi_dn (fraction of slippery grains)",
      {},
      "top right"};
  f.main.extra = "set yrange [-0.05:1.05]";  // the continuum's erosion (Phi_dn < 0) at the top is off scale
  f.main.series.push_back({"lattice (mean +- standard error)", e.x, sp.phi_dn, sp.phi_dn_err, kPoints});
  if (m.ok && !m.phi.x.empty()) {
    std::vector<double> lo, hi;
    for (std::size_t i = 0; i < m.phi.x.size(); ++i) {
      lo.push_back(m.phi.predicted_dn[i] - m.phi.band[i]);
      hi.push_back(m.phi.predicted_dn[i] + m.phi.band[i]);
    }
    std::vector<double> local_dn;
    for (double v : m.phi.local) local_dn.push_back(1.0 - v);
    f.main.series.push_back({fmt::format("Eq. 7, measured R_up/R, r = {:.3g}: chi2/points = {:.3g}",
                                         m.exponent.r.value, m.phi.chi2_per_point()),
                             m.phi.x, local_dn, m.phi.local_err, "points pt 6 ps 1.0 lc rgb '#ff7f0e'"});
    f.main.series.push_back(
        {fmt::format("Eqs. 4-7, closed form: chi2/points = {:.3g}", m.phi.chi2_closed_per_point()),
         m.phi.x,
         m.phi.predicted_dn,
         {},
         "lines lw 2 lc rgb '#d62728'"});
    f.main.series.push_back({"+-1 sigma_r", m.phi.x, lo, {}, "lines lw 1 dt 2 lc rgb '#d62728'"});
    f.main.series.push_back({"", m.phi.x, hi, {}, "lines lw 1 dt 2 lc rgb '#d62728'"});
  }
  if (ov.ok && !ov.profiles.phi_dn.empty())
    f.main.series.push_back(
        {"continuum (Newton)", ov.profiles.x, ov.profiles.phi_dn, {}, "lines lw 2 dt 4 lc rgb '#2ca02c'"});
  return f;
}

// continuum-cost: the overlay's work-precision (error against wall time), the scene's N marked. Its
// times make it (with timing.json) the one figure that differs between identical runs.
FigureSpec continuum_cost_spec(const RunFigures& from) {
  const Scene& scene = from.scene;
  const compare::ContinuumOverlay& ov = from.study.overlay;
  FigureSpec f;
  f.comments = from.provenance;
  f.title = fmt::format("{}: what the continuum's accuracy costs (grid-sequenced Newton)", scene.name);
  f.main = {fmt::format("error where the lattice is compared, against N = {} cells; labels: N",
                        ov.cost.reference_N),
            "wall time of one steady solve (s)",
            "max(|R/R_ref - 1|, |theta - theta_ref|/max|theta_ref|)",
            {},
            "top right"};
  f.main.log_x = f.main.log_y = true;
  PlotSeries all{"Newton, N = N0/8 ... 2 N0", {}, {}, {}, "linespoints pt 7 ps 1 lc rgb '#1f77b4'"};
  PlotSeries chosen{"", {}, {}, {}, "points pt 6 ps 3 lw 2 lc rgb '#d62728'"};
  std::string labels;
  for (const compare::CostPoint& c : ov.cost.points) {
    all.x.push_back(c.seconds);
    all.y.push_back(c.error);
    labels += fmt::format("set label 'N = {}' at {},{} offset 1,0.5\n", c.N, c.seconds, c.error);
    if (c.is_default) {
      chosen.label = fmt::format("the scene's continuum.N = {} (the overlay)", c.N);
      chosen.x.push_back(c.seconds);
      chosen.y.push_back(c.error);
    }
  }
  f.main.series.push_back(all);
  if (!chosen.x.empty()) f.main.series.push_back(chosen);
  f.main.extra = labels;
  return f;
}

// fig5: local r(x).
FigureSpec fig5_spec(const RunFigures& from) {
  const Scene& scene = from.scene;
  const compare::Study& st = from.study;
  const compare::MixtureStudy& m = from.study.mix;
  FigureSpec f;
  f.comments = from.provenance;
  f.title = fmt::format("{}: segregation exponent r(x) (paper Fig. 5)", scene.name);
  f.main = {"local r(x) = d ln(R_up/R_dn)/d ln x over 7 columns; filled: in the automatic range",
            kX,
            "r (dimensionless)",
            {},
            "top left"};
  if (m.exponent.local.x.size() == m.exponent.local.r.size()) {
    const compare::LocalExponent& l = m.exponent.local;
    PlotSeries in{"in range", {}, {}, {}, "points pt 7 ps 0.7 lc rgb '#d62728'"},
        out{"outside the range", {}, {}, {}, "points pt 6 ps 0.7 lc rgb '#7f7f7f'"};
    for (std::size_t i = 0; i < l.x.size(); ++i) {
      PlotSeries& s = i < l.in_range.size() && l.in_range[i] ? in : out;
      s.x.push_back(l.x[i]);
      s.y.push_back(l.r[i]);
      s.err.push_back(l.r_err[i]);
    }
    f.main.series.push_back(out);
    f.main.series.push_back(in);
    // y range from the 5-95 % quantiles of the local r: the steep values at the top of the pile (the feed
    // boundary) would squash the rest; they stay in fig5.csv.
    std::vector<double> finite;
    for (double v : l.r)
      if (std::isfinite(v)) finite.push_back(v);
    if (finite.size() >= 5) {
      std::sort(finite.begin(), finite.end());
      const double q5 = finite[finite.size() / 20], q95 = finite[finite.size() - 1 - finite.size() / 20];
      const double pad = 0.3 * (q95 - q5) + 0.1;
      f.main.extra =
          fmt::format("set xrange [0:{}]\nset yrange [{}:{}]", st.L, std::min(0.0, q5 - pad), q95 + pad);
      f.main.title += "; y: 5-95 % of the values";
    }
  }
  if (m.ok) {
    const double lo = m.exponent.range.x_lo, hi = m.exponent.range.x_hi, r = m.exponent.r.value,
                 se = m.exponent.r.error;
    f.main.series.push_back({fmt::format("global r = {:.3f} +- {:.3f}", r, se),
                             {lo, hi},
                             {r, r},
                             {},
                             "lines lw 2 lc rgb 'black'"});
    f.main.series.push_back({"+-1 sigma",
                             {lo, hi, kNaN, lo, hi},
                             {r - se, r - se, kNaN, r + se, r + se},
                             {},
                             "lines lw 1 dt 2 lc rgb 'black'"});
  }
  // The segment exponents of the constancy measure: each a bar over its segment.
  const compare::ExponentConstancy& c = m.constancy;
  PlotSeries seg{fmt::format("segment r: relative spread {:.0f} %", 100 * c.relative_spread),
                 {},
                 {},
                 {},
                 "lines lw 3 lc rgb '#1f77b4'"};
  for (std::size_t k = 0; k < c.segments.size(); ++k) {
    const compare::ExponentSegment& g = c.segments[k];
    if (!std::isfinite(g.r.value)) continue;
    seg.x.insert(seg.x.end(), {g.x_lo, g.x_hi, kNaN});
    seg.y.insert(seg.y.end(), {g.r.value, g.r.value, kNaN});
  }
  if (!seg.x.empty()) f.main.series.push_back(seg);
  return f;
}

}  // namespace

std::vector<fs::path> write_run_figures(const fs::path& dir, const Scene& scene,
                                        const lattice::EnsembleProfiles& e, const compare::Study& st,
                                        const std::vector<std::string>& provenance, int columns,
                                        std::int64_t particles) {
  const RunFigures from{scene, e, st, provenance};
  std::vector<fs::path> files = write_snapshots(dir, from, columns, particles);
  auto add = [&](const std::vector<fs::path>& f) { files.insert(files.end(), f.begin(), f.end()); };
  if (st.joint.best_fit()) {
    add(write_joint_figures(dir, scene, e, st, provenance, rt_transform_inset(st.one),
                            e.two_species ? &st.joint_data : nullptr));
  } else {
    add(compare::write_figure(dir, "fig3a", fig3a_spec(from)));
    add(compare::write_figure(dir, "fig3b", fig3b_spec(from)));
  }
  if (!e.two_species) return files;
  add(compare::write_figure(dir, "fig4a", fig4a_spec(from)));
  add(compare::write_figure(dir, "fig4b", fig4b_spec(from)));
  if (!st.overlay.cost.points.empty())
    add(compare::write_figure(dir, "continuum-cost", continuum_cost_spec(from)));
  add(compare::write_figure(dir, "fig5", fig5_spec(from)));
  return files;
}

}  // namespace silofill::study
