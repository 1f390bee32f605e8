#include "silofill/compare/theory_figure.hpp"

#include <numbers>

namespace silofill::compare {

Figure theory_figure(const continuum::TheoryProfiles& t, const std::string& title) {
  std::vector<double> theta_deg;
  for (double th : t.theta) theta_deg.push_back(th * 180.0 / std::numbers::pi);
  const bool mixture = !t.R_up.empty();

  Figure f;
  f.title = title;
  Panel R{"rolling layer", "x (lattice constants)", "R (particles per column)", {{"R(x)", t.x, t.R}}};
  if (mixture) {
    R.series.push_back({"R_up(x)", t.x, t.R_up, "lines lw 2 dt 2"});
    R.series.push_back({"R_dn(x)", t.x, t.R_dn, "lines lw 2 dt 3"});
  }
  f.panels.push_back(R);
  f.panels.push_back(
      {"surface angle", "x (lattice constants)", "theta (degrees)", {{"theta(x)", t.x, theta_deg}}});
  f.panels.push_back(
      {"static height, h(L) = 0", "x (lattice constants)", "h (lattice constants)", {{"h(x)", t.x, t.h}}});
  if (mixture) {
    f.panels.push_back({"deposit composition",
                        "x (lattice constants)",
                        "Phi",
                        {{"Phi_up(x)", t.x, t.phi_up}, {"Phi_dn(x)", t.x, t.phi_dn, "lines lw 2 dt 2"}}});
  } else {
    f.panels.push_back(
        {"rolling velocity", "x (lattice constants)", "v (lattice units per step)", {{"v(x)", t.x, t.v}}});
  }
  return f;
}

}  // namespace silofill::compare
