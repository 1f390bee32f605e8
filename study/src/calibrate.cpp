// `silofill calibrate`: the angle of repose against the friction mu of a one-species scene, measured at one
// or more silo widths (a material angle does not depend on L), and solved for the mu that gives an angle or
// an angle difference psi — by root finding on the measured curve, with the error propagated from theta's.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pile_exchange_law.hpp"
#include "run_support.hpp"
#include "silofill/compare/curve_root.hpp"
#include "silofill/compare/plot_profiles.hpp"
#include "silofill/compare/profile_table.hpp"
#include "silofill/lattice/ensemble.hpp"
#include "silofill/scene/lattice_checks.hpp"
#include "silofill/study/lattice_run.hpp"
#include "silofill/study/output_directory.hpp"
#include "silofill/study/output_header.hpp"
#include "silofill/study/support.hpp"

namespace silofill::study {

using scene::lattice_params_of;
using scene::Scene;

namespace {

namespace fs = std::filesystem;

// theta(mu) at one silo width, degrees: the window slope of [0.5 L, 0.9 L) (`theta`) and the exchange law's
// theta_rep (`law`, pile_exchange_law.hpp; NaN where it has no fit).
struct SizeCurve {
  int L = 0;
  std::int64_t particles = 0;
  std::vector<double> theta, err;
  std::vector<double> law, law_err;
};

// One of the two curves of every size.
enum class Angle { window, law };
const std::vector<double>& values(const SizeCurve& c, Angle a) {
  return a == Angle::window ? c.theta : c.law;
}
const std::vector<double>& errors(const SizeCurve& c, Angle a) {
  return a == Angle::window ? c.err : c.law_err;
}
// How the output names the curve.
const char* label(Angle a) { return a == Angle::window ? "theta" : "theta_rep (exchange law)"; }

std::optional<std::string> check_options(const CalibrateOptions& o, const std::vector<double>& mus) {
  for (double mu : mus)
    if (!(mu >= 0 && mu <= 1))
      return fmt::format("--mu: {} is not a probability (expected 0 <= mu <= 1)", mu);
  for (int L : o.sizes)
    if (L < 8) return fmt::format("--sizes: {} is too narrow a silo (expected L >= 8 columns)", L);
  if (o.angle_deg && !(*o.angle_deg > 0 && *o.angle_deg < 90))
    return fmt::format("--angle: {} is not an angle of repose (expected 0 < angle < 90 degrees)",
                       *o.angle_deg);
  if (o.psi.has_value() != o.mu_up.has_value()) return std::string("--psi and --mu-up go together");
  if (o.psi && !(*o.psi > 0 && *o.psi < std::numbers::pi / 2))
    return fmt::format("--psi: {} is not an angle difference (expected 0 < psi < pi/2 radians)", *o.psi);
  if (o.mu_up && !(*o.mu_up >= 0 && *o.mu_up <= 1))
    return fmt::format("--mu-up: {} is not a probability", *o.mu_up);
  if ((o.angle_deg || o.psi) && mus.size() < 2)
    return std::string("solving the curve needs at least 2 mu values");
  return std::nullopt;
}

SizeCurve measure(lattice::LatticeParams params, int L, const std::vector<double>& mus,
                  std::int64_t particles, const CalibrateOptions& options, std::ostream& out) {
  SizeCurve c{L, particles, {}, {}, {}, {}};
  params.columns = L;
  params.particles = particles;
  for (double mu : mus) {
    params.mu = mu;
    params.friction_on = params.mu > 0 || params.mu_wall > 0;
    Progress progress(fmt::format("silofill calibrate: L = {}, mu = {}", L, mu));
    const lattice::EnsembleProfiles e =
        lattice::run_ensemble(params, thread_count(options.threads), std::ref(progress));
    c.theta.push_back(degrees(e.theta_rep));
    c.err.push_back(degrees(e.theta_rep_err));
    const PileExchangeLaw law = pile_exchange_law(e, params);
    c.law.push_back(law.fit ? degrees(law.fit->theta_rep.value) : std::nan(""));
    c.law_err.push_back(law.fit ? degrees(law.fit->theta_rep.error) : std::nan(""));
    fmt::print(out, "L = {}, mu = {:.4g}: theta = {:.2f} +- {:.2f} deg (window), {}\n", L, mu, c.theta.back(),
               c.err.back(),
               law.fit ? fmt::format("theta_rep = {:.2f} +- {:.2f} deg, gamma = {:.3g} (exchange law)",
                                     c.law.back(), c.law_err.back(), law.fit->gamma.value)
                       : fmt::format("no exchange-law angle ({})", law.why_not));
  }
  return c;
}

// The spread of theta over the sizes at each mu (max - min), degrees.
std::vector<double> spread(const std::vector<SizeCurve>& curves, std::size_t n, Angle a) {
  std::vector<double> s(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double lo = values(curves.front(), a)[i], hi = lo;
    for (const SizeCurve& c : curves) {
      lo = std::min(lo, values(c, a)[i]);
      hi = std::max(hi, values(c, a)[i]);
    }
    s[i] = hi - lo;
  }
  return s;
}

// How many mu values have two sizes whose angles differ by more than three combined standard errors (the
// spread is then a property of the rules, not noise).
std::size_t size_dependent(const std::vector<SizeCurve>& curves, std::size_t n, Angle angle) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    bool differs = false;
    for (const SizeCurve& a : curves)
      for (const SizeCurve& b : curves) {
        const double ea = errors(a, angle)[i], eb = errors(b, angle)[i];
        differs = differs ||
                  std::abs(values(a, angle)[i] - values(b, angle)[i]) > 3.0 * std::sqrt(ea * ea + eb * eb);
      }
    count += differs ? 1 : 0;
  }
  return count;
}

// "spread of theta over L = ...: ..." for one of the curves. A NaN (no exchange-law fit) makes the spread
// NaN.
std::string spread_line(const std::vector<SizeCurve>& curves, const std::vector<double>& mus,
                        const std::vector<int>& sizes, Angle a) {
  const std::vector<double> s = spread(curves, mus.size(), a);
  if (std::any_of(s.begin(), s.end(), [](double v) { return std::isnan(v); }))
    return fmt::format("spread of {} over L = {}: not defined (some mu has no exchange-law fit)", label(a),
                       fmt::join(sizes, ", "));
  const auto worst = std::max_element(s.begin(), s.end());
  const std::size_t dependent = size_dependent(curves, mus.size(), a);
  return fmt::format(
      "spread of {} over L = {}: largest {:.2f} deg (at mu = {:.4g}); {}", label(a), fmt::join(sizes, ", "),
      *worst, mus[static_cast<std::size_t>(worst - s.begin())],
      dependent == 0
          ? std::string("every mu agrees across the sizes within 3 standard errors")
          : fmt::format("{} of {} mu values differ between sizes by more than 3 standard errors: not "
                        "a material angle at this precision",
                        dependent, mus.size()));
}

// The --angle and --psi solutions at every size on one curve, as lines for stdout and the CSV header.
std::vector<std::string> solve(const CalibrateOptions& o, const std::vector<double>& mus,
                               const std::vector<SizeCurve>& curves, Angle a) {
  std::vector<std::string> lines;
  const std::string tag = a == Angle::window ? "" : " (exchange law)";
  for (const SizeCurve& c : curves) {
    const std::vector<double>&theta = values(c, a), &err = errors(c, a);
    if (std::any_of(theta.begin(), theta.end(), [](double v) { return std::isnan(v); })) {
      if (o.angle_deg || o.psi)
        lines.push_back(fmt::format("L = {}: not solved{}: some mu has no exchange-law fit", c.L, tag));
      continue;
    }
    if (o.angle_deg) {
      const compare::CurveRoot r = compare::curve_root(mus, theta, err, *o.angle_deg);
      lines.push_back(
          r.found ? fmt::format("L = {}: theta = {:.2f} deg at mu = {:.4f} +- {:.4f}{}", c.L, *o.angle_deg,
                                r.x, r.x_err, tag)
                  : fmt::format("L = {}: no mu for theta = {:.2f} deg{}: {}", c.L, *o.angle_deg, tag, r.why));
    }
    if (o.psi) {
      const compare::CurveValue up = compare::curve_value(mus, theta, err, *o.mu_up);
      if (!std::isfinite(up.y)) {
        lines.push_back(fmt::format("L = {}: --mu-up {} is outside the measured mu range", c.L, *o.mu_up));
        continue;
      }
      const double target = up.y - degrees(*o.psi);
      const compare::CurveRoot r = compare::curve_root(mus, theta, err, target, up.err);
      lines.push_back(r.found
                          ? fmt::format("L = {}: psi = {} rad below theta(mu_up = {}) = {:.2f} +- {:.2f} deg "
                                        "at mu_dn = {:.4f} +- {:.4f}{}",
                                        c.L, *o.psi, *o.mu_up, up.y, up.err, r.x, r.x_err, tag)
                          : fmt::format("L = {}: no mu_dn for psi = {} rad{}: {}", c.L, *o.psi, tag, r.why));
    }
  }
  return lines;
}

void plot(const fs::path& file, const std::string& title, const std::vector<double>& mus,
          const std::vector<SizeCurve>& curves) {
  compare::Figure f;
  f.title = title;
  f.columns = 1;
  f.width = 900;
  f.height = 650;
  compare::Panel panel{"angle of repose against friction", "mu", "theta_rep (degrees)", {}};
  for (const SizeCurve& c : curves)
    panel.series.push_back(
        {fmt::format("window slope, L = {}", c.L), mus, c.theta, "yerrorlines lw 2 pt 7", {c.err}});
  for (const SizeCurve& c : curves)
    panel.series.push_back({fmt::format("exchange-law theta_rep, L = {}", c.L),
                            mus,
                            c.law,
                            "yerrorlines lw 2 dt 2 pt 6",
                            {c.law_err}});
  panel.series.push_back({"paper (Karolyi et al. 1998)", {0.152, 0.25}, {48.0, 57.0}, "points pt 5 ps 2"});
  f.panels.push_back(panel);
  compare::plot_png(file, f);
}

}  // namespace

int calibrate_command(const CalibrateOptions& options, std::ostream& out, std::ostream& err) {
  std::optional<Scene> scene = load_selected_scene(options.scene, err);
  if (!scene) return kExitBadInput;
  if (options.members) scene->lattice.members = *options.members;
  std::vector<double> mus = options.mu;
  if (mus.empty())
    for (int i = 1; i <= 10; ++i) mus.push_back(0.05 * i);
  if (const auto problem = check_options(options, mus)) {
    fmt::print(err, "silofill calibrate: {}\n", *problem);
    return kExitBadInput;
  }
  if (scene->is_mixture()) {
    fmt::print(err,
               "{}: mixture: calibrate sweeps the friction of one species (expected a scene without a "
               "[mixture] table)\n",
               scene->source);
    return kExitBadInput;
  }
  std::optional<lattice::LatticeParams> params = lattice_params_of(*scene, err);
  if (!params) return kExitBadInput;
  const fs::path dir = options.out_dir.value_or(fs::path("out") / "calibration");
  const auto claim = claim_output_directory(dir, "calibrate", ClaimMode::fresh, err);
  if (!claim) return kExitBadInput;
  const int L0 = params->columns;
  const std::vector<int> sizes = options.sizes.empty() ? std::vector<int>{L0} : options.sizes;

  std::vector<SizeCurve> curves;
  for (int L : sizes) {
    const double scale = static_cast<double>(L) / L0;
    const auto particles =
        static_cast<std::int64_t>(std::llround(static_cast<double>(params->particles) * scale * scale));
    curves.push_back(measure(*params, L, mus, particles, options, out));
  }

  compare::ProfileTable table;
  table.comments = scene_header_lines(*scene, result_relevant_command_line(options.command_line));
  table.comments.push_back(
      "theta_deg_L<L>: slope angle of the upper part of the pile (columns [0.5 L, 0.9 L)) at silo width L, "
      "mean "
      "and standard error over the members; lattice.mu is replaced by each mu in turn, silo.L by each size, "
      "lattice.particles scaled with (L / L_scene)^2");
  table.comments.push_back(
      "theta_law_deg_L<L>: theta_rep of the exchange law theta(x) = theta_rep - K/R(x) fitted over [0.1 L, "
      "0.9 L] "
      "(summary.json's exchange_law in `silofill lattice`): the angle at which the exchange vanishes, which "
      "does not carry the finite pile's deficit K/R; NaN where the fit has no data (a column without rolling "
      "grains)");
  for (const SizeCurve& c : curves)
    table.comments.push_back(fmt::format("L = {}: {} particles per member", c.L, c.particles));
  table.add_column("mu", mus);
  for (const SizeCurve& c : curves) {
    table.add_column(fmt::format("theta_deg_L{}", c.L), c.theta);
    table.add_column(fmt::format("theta_deg_err_L{}", c.L), c.err);
  }
  if (curves.size() > 1) table.add_column("theta_spread_deg", spread(curves, mus.size(), Angle::window));
  for (const SizeCurve& c : curves) {
    table.add_column(fmt::format("theta_law_deg_L{}", c.L), c.law);
    table.add_column(fmt::format("theta_law_deg_err_L{}", c.L), c.law_err);
  }
  if (curves.size() > 1) {
    table.add_column("theta_law_spread_deg", spread(curves, mus.size(), Angle::law));
    for (Angle a : {Angle::window, Angle::law}) fmt::print(out, "{}\n", spread_line(curves, mus, sizes, a));
  }
  for (Angle a : {Angle::window, Angle::law})
    for (const std::string& line : solve(options, mus, curves, a)) {
      fmt::print(out, "{}\n", line);
      table.comments.push_back(line);
    }
  compare::write_csv(dir / "calibration.csv", table);
  plot(dir / "calibration.png",
       fmt::format("silofill calibrate: {} ({} members per mu)", scene->name, scene->lattice.members), mus,
       curves);
  fmt::print(out, "wrote {}\nwrote {}\n", (dir / "calibration.csv").string(),
             (dir / "calibration.png").string());
  return kExitOk;
}

}  // namespace silofill::study
