// `silofill calibrate`: the angle of repose against the friction mu of a one-species scene, measured at one
// or more silo widths (a material angle does not depend on L), and solved for the mu that gives an angle or
// an angle difference psi — by root finding on the measured curve, with the error propagated from theta's.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "command_support.hpp"
#include "lattice_setup.hpp"
#include "silofill/app/command_lattice.hpp"
#include "silofill/app/output_header.hpp"
#include "silofill/compare/curve_root.hpp"
#include "silofill/compare/plot_profiles.hpp"
#include "silofill/compare/profile_table.hpp"
#include "silofill/lattice/ensemble.hpp"

namespace silofill::app {
namespace {

namespace fs = std::filesystem;

// theta(mu) at one silo width, degrees.
struct SizeCurve {
  int L = 0;
  std::int64_t particles = 0;
  std::vector<double> theta, err;
};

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
  SizeCurve c{L, particles, {}, {}};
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
    fmt::print(out, "L = {}, mu = {:.4g}: theta = {:.2f} +- {:.2f} deg\n", L, mu, c.theta.back(),
               c.err.back());
  }
  return c;
}

// The spread of theta over the sizes at each mu (max - min), degrees.
std::vector<double> spread(const std::vector<SizeCurve>& curves, std::size_t n) {
  std::vector<double> s(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double lo = curves.front().theta[i], hi = lo;
    for (const SizeCurve& c : curves) {
      lo = std::min(lo, c.theta[i]);
      hi = std::max(hi, c.theta[i]);
    }
    s[i] = hi - lo;
  }
  return s;
}

// How many mu values have two sizes whose angles differ by more than three combined standard errors (the
// spread is then a property of the rules, not noise).
std::size_t size_dependent(const std::vector<SizeCurve>& curves, std::size_t n) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    bool differs = false;
    for (const SizeCurve& a : curves)
      for (const SizeCurve& b : curves)
        differs = differs || std::abs(a.theta[i] - b.theta[i]) >
                                 3.0 * std::sqrt(a.err[i] * a.err[i] + b.err[i] * b.err[i]);
    count += differs ? 1 : 0;
  }
  return count;
}

// The --angle and --psi solutions at every size, as lines for stdout and the CSV header.
std::vector<std::string> solve(const CalibrateOptions& o, const std::vector<double>& mus,
                               const std::vector<SizeCurve>& curves) {
  std::vector<std::string> lines;
  for (const SizeCurve& c : curves) {
    if (o.angle_deg) {
      const compare::CurveRoot r = compare::curve_root(mus, c.theta, c.err, *o.angle_deg);
      lines.push_back(
          r.found ? fmt::format("L = {}: theta = {:.2f} deg at mu = {:.4f} +- {:.4f}", c.L, *o.angle_deg, r.x,
                                r.x_err)
                  : fmt::format("L = {}: no mu for theta = {:.2f} deg: {}", c.L, *o.angle_deg, r.why));
    }
    if (o.psi) {
      const compare::CurveValue up = compare::curve_value(mus, c.theta, c.err, *o.mu_up);
      if (!std::isfinite(up.y)) {
        lines.push_back(fmt::format("L = {}: --mu-up {} is outside the measured mu range", c.L, *o.mu_up));
        continue;
      }
      const double target = up.y - degrees(*o.psi);
      const compare::CurveRoot r = compare::curve_root(mus, c.theta, c.err, target, up.err);
      lines.push_back(r.found
                          ? fmt::format("L = {}: psi = {} rad below theta(mu_up = {}) = {:.2f} +- {:.2f} deg "
                                        "at mu_dn = {:.4f} +- {:.4f}",
                                        c.L, *o.psi, *o.mu_up, up.y, up.err, r.x, r.x_err)
                          : fmt::format("L = {}: no mu_dn for psi = {} rad: {}", c.L, *o.psi, r.why));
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
        {fmt::format("lattice, L = {}", c.L), mus, c.theta, "yerrorlines lw 2 pt 7", {c.err}});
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
  for (const SizeCurve& c : curves)
    table.comments.push_back(fmt::format("L = {}: {} particles per member", c.L, c.particles));
  table.add_column("mu", mus);
  for (const SizeCurve& c : curves) {
    table.add_column(fmt::format("theta_deg_L{}", c.L), c.theta);
    table.add_column(fmt::format("theta_deg_err_L{}", c.L), c.err);
  }
  if (curves.size() > 1) {
    const std::vector<double> s = spread(curves, mus.size());
    table.add_column("theta_spread_deg", s);
    const auto worst = std::max_element(s.begin(), s.end());
    const std::size_t dependent = size_dependent(curves, mus.size());
    fmt::print(out, "spread of theta over L = {}: largest {:.2f} deg (at mu = {:.4g}); {}\n",
               fmt::join(sizes, ", "), *worst, mus[static_cast<std::size_t>(worst - s.begin())],
               dependent == 0 ? std::string("every mu agrees across the sizes within 3 standard errors")
                              : fmt::format("{} of {} mu values differ between sizes by more than 3 standard "
                                            "errors: not a material angle at this precision",
                                            dependent, mus.size()));
  }
  for (const std::string& line : solve(options, mus, curves)) {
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

}  // namespace silofill::app
