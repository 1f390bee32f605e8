// `silofill theory` and `silofill run`: the closed-form steady state of a scene, as CSV (+ PNG, + JSON).
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <nlohmann/json.hpp>
#include <numbers>

#include "silofill/app/commands.hpp"
#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/profile_table.hpp"
#include "silofill/compare/theory_figure.hpp"
#include "silofill/continuum/theory_profiles.hpp"
#include "silofill/scene/scene.hpp"
#include "silofill/study/build_info.hpp"
#include "silofill/study/output_directory.hpp"
#include "silofill/study/output_header.hpp"
#include "silofill/study/support.hpp"

namespace silofill::app {

using study::claim_output_directory;
using study::ClaimMode;
using study::scene_header_lines;

using scene::Scene;

namespace {

namespace fs = std::filesystem;
using continuum::RootStatus;

std::string model_line(const continuum::TheoryParams& p) {
  std::string line = fmt::format("model: flow = {}, slope = {}", continuum::to_string(p.flow),
                                 continuum::to_string(p.slope));
  if (p.lambda != 0.0)
    line += fmt::format(", velocity v0 + lambda (theta - theta_rep), R_t form = {}",
                        continuum::to_string(p.rt_form));
  else
    line += ", constant velocity v0";
  if (p.mixture) line += ", mixture: Eqs. 4-7 (closure A)";
  return line;
}

compare::ProfileTable profile_table(const Scene& scene, const continuum::TheoryProfiles& t,
                                    const std::string& command_line) {
  compare::ProfileTable table;
  table.comments = scene_header_lines(scene, command_line);
  table.comments.push_back(model_line(scene.theory));
  table.comments.push_back(
      "columns: x, h (h(L) = 0), theta (radians), R (rolling particles per column), v (rolling velocity)" +
      std::string(scene.is_mixture()
                      ? ", R_up, R_dn, phi_up, phi_dn (deposit composition; phi_dn < 0: erosion)"
                      : "") +
      ", status (ok | no_solution below the turning point)");
  if (t.turning_point_x > 0)
    table.comments.push_back(fmt::format("turning point x* = {:.17g}", t.turning_point_x));
  if (scene.is_mixture()) table.comments.push_back(fmt::format("exponent r = {:.17g}", t.r));
  table.add_column("x", t.x);
  table.add_column("h", t.h);
  table.add_column("theta", t.theta);
  table.add_column("R", t.R);
  table.add_column("v", t.v);
  if (scene.is_mixture()) {
    table.add_column("R_up", t.R_up);
    table.add_column("R_dn", t.R_dn);
    table.add_column("phi_up", t.phi_up);
    table.add_column("phi_dn", t.phi_dn);
  }
  std::vector<std::string> status;
  for (RootStatus s : t.status) status.push_back(s == RootStatus::ok ? "ok" : "no_solution");
  table.add_text_column("status", std::move(status));
  return table;
}

struct Written {
  Scene scene;
  continuum::TheoryProfiles profiles;
  fs::path dir;
  std::vector<fs::path> files;
};

std::optional<Written> write_theory(const TheoryOptions& options, std::ostream& err) {
  std::optional<Scene> scene = load_selected_scene(options.scene, err);
  if (!scene) return std::nullopt;
  Written w{*scene,
            continuum::compute_theory_profiles(scene->theory),
            options.out_dir.value_or(fs::path("out") / scene->name),
            {}};
  const auto claim = claim_output_directory(w.dir, "theory", ClaimMode::fresh, err);
  if (!claim) return std::nullopt;
  compare::write_csv(w.dir / "profiles.csv", profile_table(w.scene, w.profiles, options.command_line));
  w.files.push_back(w.dir / "profiles.csv");
  if (options.plot) {
    compare::plot_png(w.dir / "profiles.png",
                      compare::theory_figure(w.profiles, fmt::format("silofill theory: {}", w.scene.name)));
    w.files.push_back(w.dir / "profiles.png");
  }
  return w;
}

}  // namespace

int theory_command(const TheoryOptions& options, std::ostream& out, std::ostream& err) {
  const std::optional<Written> w = write_theory(options, err);
  if (!w) return kExitBadInput;
  for (const fs::path& f : w->files) fmt::print(out, "wrote {}\n", f.string());
  return kExitOk;
}

}  // namespace silofill::app
