#include "r_definitions.hpp"

#include <cmath>

#include "silofill/compare/linearity_fit.hpp"
#include "silofill/compare/velocity_fit.hpp"

namespace silofill::compare {
namespace {

struct Profile {
  std::vector<double> x, y, s;
};

// v = J/R_def per column (errors of J and R_def added in quadrature), divided by cos theta when along.
Profile speeds(const lattice::EnsembleProfiles& e, const std::vector<double>& R,
               const std::vector<double>& R_err, bool along) {
  Profile p;
  for (std::size_t i = 0; i < e.x.size(); ++i) {
    if (!(R[i] > 0 && R_err[i] > 0 && std::isfinite(e.J[i]) && std::isfinite(e.theta[i]))) continue;
    const double c = along ? std::cos(e.theta[i]) : 1.0;
    p.x.push_back(e.x[i]);
    p.y.push_back(e.J[i] / (R[i] * c));
    p.s.push_back(std::hypot(e.J_err[i] / R[i], e.J[i] * R_err[i] / (R[i] * R[i])) / c);
  }
  return p;
}

RDefinition definition(const lattice::EnsembleProfiles& e, const std::string& name,
                       const std::vector<double>& R, const std::vector<double>& R_err, double lo, double hi) {
  RDefinition d;
  d.name = name;
  auto attempt = [&](auto&& f) {
    try {
      f();
    } catch (const std::exception& ex) {
      d.note += (d.note.empty() ? "" : "; ") + std::string(ex.what());
    }
  };
  attempt([&] {
    const Profile v = speeds(e, R, R_err, false);
    const VelocityFit f = fit_velocity(v.x, v.y, v.s, lo, hi);
    d.v0 = f.v0;
    d.a = f.a;
  });
  attempt([&] {
    const Profile v = speeds(e, R, R_err, true);
    const VelocityFit f = fit_velocity(v.x, v.y, v.s, lo, hi);
    d.v0_along = f.v0;
    d.a_along = f.a;
  });
  attempt([&] {
    const LinearityFit f = fit_linearity(e.x, R, R_err, lo, hi);
    d.proportional_chi2_per_dof = f.proportional.chi2_per_dof();
    d.offset = f.offset;
  });
  return d;
}

}  // namespace

std::vector<RDefinition> r_definitions(const lattice::EnsembleProfiles& e, double lo, double hi) {
  std::vector<RDefinition> out;
  if (e.R_moving.size() != e.x.size() || e.R_moving_err.size() != e.x.size()) return out;
  out.push_back(definition(e, "R: every non-bulk grain within flight_rows of the top", e.R, e.R_err, lo, hi));
  out.push_back(definition(e, "R_moving: the movers alone", e.R_moving, e.R_moving_err, lo, hi));
  return out;
}

}  // namespace silofill::compare
