// The profile figures of a one-species `silofill run` with a joint fit (issue 34 item 3): each draws the
// jointly fitted continuum (the AIC-best form) over the lattice, the pulls (lattice - continuum)/sigma in a
// panel under it, the fit window shaded, and the inner zone (x < c = v0/gamma) and the top of the pile
// (x > 0.9 L) marked where the theory is not expected to hold.
//   fig3a  R(x)            (and the paper's Fig. 3a inset, the R_t transform of the one-by-one fits)
//   fig3b  h(x)            the continuum's integral of tan(theta), matched to the lattice's mean over the
//                          fit window (the co-moving frame fixes h only up to a constant)
//   fig3c  theta(x)        degrees
//   fig3d  the mass balance: the rolling flux J(x), J + JF with the fliers, Q x/L and the continuum's v R
//   fig4c, fig4d  two species: f = R_up/R and the deposit's Phi_dn
#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "run_figures.hpp"
#include "silofill/compare/figure_files.hpp"
#include "silofill/study/support.hpp"

namespace silofill::study {
namespace {

namespace fs = std::filesystem;
using compare::FigureSpec;
using compare::PlotPanel;
using compare::PlotSeries;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kX = kFigureX;
const char* const kPoints = kFigurePoints;
const char* const kModel = "lines lw 2 lc rgb '#d62728'";

struct JointFigures {
  const scene::Scene& scene;
  const lattice::EnsembleProfiles& e;
  const compare::Study& st;
  const compare::JointFormFit& fit;
  const std::vector<std::string>& provenance;
};

std::string model_label(const JointFigures& j) {
  return fmt::format("continuum, joint fit ({}{}, chi2/dof = {:.3g})", j.fit.name,
                     j.fit.mixture ? "" : " form", j.fit.fit.chi2_per_dof());
}

// The window, the inner zone and the top of the pile, on a panel.
void mark(PlotPanel& p, const JointFigures& j) {
  p.shaded.push_back({j.st.joint.x_lo, j.st.joint.x_hi});
  // The thin-flow inner zone (one species, closure B); closure A's deficit is uniform.
  const double c = j.fit.best.v0 / j.fit.best.gamma;
  const bool thin = !j.fit.mixture || j.fit.closure == compare::MixtureClosure::B;
  if (thin && c > 0 && c < j.st.L) p.marks.push_back({c, fmt::format("c = v0/gamma = {:.3g}", c)});
  p.marks.push_back({0.9 * j.st.L, "top of the pile"});
}

PlotPanel pull_panel(const JointFigures& j, const std::vector<double>& pulls, const std::string& what) {
  PlotPanel p{fmt::format("pulls of {} (lattice - continuum)/sigma; shaded: the fit window", what),
              kX,
              "pull",
              {},
              "off"};
  p.extra = "set yrange [-30<*<-4:4<*<30]";  // at least +-4, at most +-30 (the inner zone's pulls are larger)
  p.series.push_back({"pull", j.e.x, pulls, {}, "points pt 7 ps 0.5 lc rgb 'black'"});
  p.series.push_back({"+3", {0, j.st.L}, {3, 3}, {}, "lines lw 1 dt 2 lc rgb '#888888'"});
  p.series.push_back({"-3", {0, j.st.L}, {-3, -3}, {}, "lines lw 1 dt 2 lc rgb '#888888'"});
  mark(p, j);
  return p;
}

FigureSpec base(const JointFigures& j, const std::string& title) {
  FigureSpec f;
  f.comments = j.provenance;
  f.comments.push_back("continuum: " + j.st.overlay.note);
  f.title = fmt::format("{}: {}, {} members", j.scene.name, title, j.st.members);
  return f;
}

FigureSpec fig3a(const JointFigures& j, const std::optional<PlotPanel>& inset) {
  FigureSpec f = base(j, "rolling layer R(x) (paper Fig. 3a)");
  f.main = {"R(x): lattice and the jointly fitted continuum",
            kX,
            "R (rolling particles per column)",
            {},
            "top left"};
  f.main.series.push_back({"lattice (mean +- standard error)", j.e.x, j.e.R, j.e.R_err, kPoints});
  f.main.series.push_back({model_label(j), j.fit.model.x, j.fit.model.R, {}, kModel});
  mark(f.main, j);
  f.residual = pull_panel(j, j.fit.pull_R, "R");
  f.inset = inset;
  f.height = 1100;
  return f;
}

FigureSpec fig3b(const JointFigures& j) {
  FigureSpec f = base(j, "pile height h(x) (paper Fig. 3b)");
  f.main = {
      "h(x): lattice (rows x sqrt(3)/2) and the continuum's integral of tan(theta), matched on the window",
      kX,
      "h (lattice constants)",
      {},
      "top left"};
  // The continuum's constant: its mean over the fit window's columns equals the lattice's there.
  double dm = 0;
  int n = 0;
  for (std::size_t i = 0; i < j.e.x.size(); ++i)
    if (j.e.x[i] >= j.st.joint.x_lo && j.e.x[i] <= j.st.joint.x_hi && std::isfinite(j.fit.model.h[i]) &&
        std::isfinite(j.e.h[i])) {
      dm += j.e.h[i] - j.fit.model.h[i];
      ++n;
    }
  std::vector<double> hc = j.fit.model.h, pull(j.e.x.size(), kNaN);
  for (double& v : hc) v += n ? dm / n : 0.0;
  for (std::size_t i = 0; i < hc.size(); ++i)
    if (j.e.h_err[i] > 0) pull[i] = (j.e.h[i] - hc[i]) / j.e.h_err[i];
  f.main.series.push_back({"lattice (mean +- standard error)", j.e.x, j.e.h, j.e.h_err, kPoints});
  f.main.series.push_back({model_label(j), j.e.x, hc, {}, kModel});
  mark(f.main, j);
  f.residual = pull_panel(j, pull, "h (not fitted: the integral of the fitted theta)");
  return f;
}

FigureSpec fig3c(const JointFigures& j) {
  FigureSpec f = base(j, "slope angle theta(x) = arctan(dh/dx)");
  f.main = {"theta(x): lattice (windowed slope) and the jointly fitted continuum",
            kX,
            "theta (degrees)",
            {},
            "bottom right"};
  std::vector<double> t, te, tc;
  for (std::size_t i = 0; i < j.e.x.size(); ++i) {
    t.push_back(degrees(j.e.theta[i]));
    te.push_back(degrees(j.e.theta_err[i]));
    tc.push_back(degrees(j.fit.model.theta[i]));
  }
  f.main.extra = "set yrange [0:*]";
  f.main.series.push_back({"lattice (mean +- standard error)", j.e.x, t, te, kPoints});
  f.main.series.push_back({model_label(j), j.e.x, tc, {}, kModel});
  auto level = [&](const char* name, double rad) {
    const double deg = degrees(rad);
    f.main.series.push_back({fmt::format("{} = {:.2f} deg (joint fit)", name, deg),
                             {0, j.st.L},
                             {deg, deg},
                             {},
                             "lines lw 1 dt 2 lc rgb 'black'"});
  };
  if (j.fit.mixture && j.fit.closure == compare::MixtureClosure::A) {
    // Closure A's slope for a pure layer of a is theta_a - q Q/(gamma L), not theta_a (joint_fit.hpp).
    const double delta = j.fit.best.q * j.st.joint.Q / (j.fit.best.gamma * j.st.L);
    for (auto [name, rad] :
         {std::pair{"pure up layer, theta_up - qQ/(gamma L)", j.fit.best.theta_up - delta},
          std::pair{"pure dn layer, theta_dn - qQ/(gamma L)", j.fit.best.theta_dn - delta}})
      if (rad > 0 && rad < 1.5707963267948966) level(name, rad);
  } else if (j.fit.mixture) {
    level("theta_up", j.fit.best.theta_up);
    level("theta_dn", j.fit.best.theta_dn);
  } else {
    level("theta_rep", j.fit.best.theta_rep);
  }
  mark(f.main, j);
  f.residual = pull_panel(j, j.fit.pull_theta, "theta (every slope-window-th column is fitted)");
  return f;
}

FigureSpec fig3d(const JointFigures& j) {
  FigureSpec f = base(j, "mass balance of the rolling layer");
  f.main = {"leftward flux: the rolling layer's J(x), with the fliers' J + JF, against Q x/L",
            kX,
            "flux (particles per step)",
            {},
            "bottom right"};
  f.main.series.push_back(
      {"J, the rolling layer (mean +- standard error)", j.e.x, j.e.J, j.e.J_err, kPoints});
  if (std::isfinite(j.st.mass.flier_share.value)) {
    std::vector<double> all, all_err;
    for (std::size_t i = 0; i < j.e.x.size(); ++i) {
      all.push_back(j.e.J[i] + j.e.JF[i]);
      all_err.push_back(std::hypot(j.e.J_err[i], j.e.JF_err[i]));
    }
    f.main.series.push_back(
        {"J + JF, with the fliers", j.e.x, all, all_err, "points pt 6 ps 0.6 lc rgb '#2ca02c'"});
  }
  const double Qf = j.st.mass.Q_fed;
  f.main.series.push_back({fmt::format("Q_fed x/L (the feed taken, Q_fed = {:.4g})", Qf),
                           {0, j.st.L},
                           {0, Qf},
                           {},
                           "lines lw 1 lc rgb 'black'"});
  f.main.series.push_back(
      {"Q x/L (nominal)", {0, j.st.L}, {0, j.st.Q}, {}, "lines lw 1 dt 2 lc rgb 'black'"});
  f.main.series.push_back({model_label(j) + fmt::format(", v R, fed with q Q, q = {:.3f}", j.fit.best.q),
                           j.fit.model.x,
                           j.fit.model.J,
                           {},
                           kModel});
  mark(f.main, j);
  f.residual = pull_panel(j, j.fit.pull_J, "J");
  return f;
}

// Two species: f = R_up/R (fig4c) and the deposit's Phi_dn (fig4d) against the jointly fitted continuum.
FigureSpec fig4c(const JointFigures& j, const compare::JointFitData& d) {
  FigureSpec f = base(j, "composition of the rolling layer f = R_up/R");
  f.main = {"f(x) = R_up/R: lattice (ratio of the means) and the jointly fitted continuum",
            kX,
            "f",
            {},
            "bottom right"};
  f.main.extra = "set yrange [0:1]";
  f.main.series.push_back({"lattice (mean +- standard error)", j.e.x, d.f, d.f_err, kPoints});
  f.main.series.push_back({model_label(j), j.fit.model.x, j.fit.model.f, {}, kModel});
  mark(f.main, j);
  f.residual = pull_panel(j, j.fit.pull_f, "f");
  return f;
}

FigureSpec fig4d(const JointFigures& j) {
  FigureSpec f = base(j, "composition of the deposit Phi_dn");
  f.main = {
      "Phi_dn(x): lattice and the jointly fitted continuum (Gamma_dn / sum Gamma; < 0 where dn is eroded)",
      kX,
      "Phi_dn",
      {},
      "bottom left"};
  f.main.extra = "set yrange [-0.1:1.05]";
  f.main.series.push_back(
      {"lattice (mean +- standard error)", j.e.x, j.e.species.phi_dn, j.e.species.phi_dn_err, kPoints});
  f.main.series.push_back({model_label(j), j.fit.model.x, j.fit.model.phi_dn, {}, kModel});
  mark(f.main, j);
  f.residual = pull_panel(j, j.fit.pull_phi, "Phi_dn");
  return f;
}

}  // namespace

std::vector<fs::path> write_joint_figures(const fs::path& dir, const scene::Scene& scene,
                                          const lattice::EnsembleProfiles& e, const compare::Study& st,
                                          const std::vector<std::string>& provenance,
                                          const std::optional<compare::PlotPanel>& rt_inset,
                                          const compare::JointFitData* mixture) {
  const JointFigures j{scene, e, st, *st.joint.best_fit(), provenance};
  std::vector<fs::path> files;
  auto add = [&](const std::vector<fs::path>& f) { files.insert(files.end(), f.begin(), f.end()); };
  add(compare::write_figure(dir, "fig3a", fig3a(j, rt_inset)));
  add(compare::write_figure(dir, "fig3b", fig3b(j)));
  add(compare::write_figure(dir, "fig3c", fig3c(j)));
  add(compare::write_figure(dir, "fig3d", fig3d(j)));
  if (j.fit.mixture && mixture) {
    add(compare::write_figure(dir, "fig4c", fig4c(j, *mixture)));
    add(compare::write_figure(dir, "fig4d", fig4d(j)));
  }
  return files;
}

}  // namespace silofill::study
