// The two-species profiles of an ensemble (ensemble.hpp): per member first, then mean and standard error.
#include <cmath>
#include <limits>

#include "silofill/lattice/ensemble.hpp"

namespace silofill::lattice {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(double a, double b) { return b > 0 ? a / b : kNaN; }

}  // namespace

SpeciesProfiles species_profiles_of(const std::vector<MemberProfiles>& members, int columns) {
  const auto n = static_cast<std::size_t>(columns);
  std::vector<std::vector<double>> R_up, R_dn, J_up, J_dn, v_up, v_dn, phi_up, phi_dn;
  SpeciesProfiles out;
  out.near_first = static_cast<int>(std::floor(0.75 * columns));
  out.far_last = static_cast<int>(std::ceil(0.25 * columns));
  std::vector<double> far, near, rise;
  for (const MemberProfiles& m : members) {
    std::vector<double> r_up(n), r_dn(n), j_up(n), j_dn(n), vu(n), vd(n), pu(n, kNaN), pd(n, kNaN);
    for (std::size_t b = 0; b < n; ++b) {
      r_up[b] = m.R_up[b];
      r_dn[b] = m.R[b] - m.R_up[b];
      j_up[b] = m.J_up[b];
      j_dn[b] = m.J[b] - m.J_up[b];
      vu[b] = ratio(j_up[b], r_up[b]);
      vd[b] = ratio(j_dn[b], r_dn[b]);
      if (m.deposited[b] > 0) {
        pu[b] = static_cast<double>(m.deposited_up[b]) / static_cast<double>(m.deposited[b]);
        pd[b] = 1.0 - pu[b];
      }
    }
    R_up.push_back(r_up);
    R_dn.push_back(r_dn);
    J_up.push_back(j_up);
    J_dn.push_back(j_dn);
    v_up.push_back(vu);
    v_dn.push_back(vd);
    phi_up.push_back(pu);
    phi_dn.push_back(pd);
    const double f = 1.0 - deposited_up_fraction(m, 0, out.far_last);
    const double c = 1.0 - deposited_up_fraction(m, out.near_first, columns);
    far.push_back(f);
    near.push_back(c);
    rise.push_back(f - c);
  }
  mean_and_error(R_up, out.R_up, out.R_up_err);
  mean_and_error(R_dn, out.R_dn, out.R_dn_err);
  mean_and_error(J_up, out.J_up, out.J_up_err);
  mean_and_error(J_dn, out.J_dn, out.J_dn_err);
  mean_and_error(v_up, out.v_up, out.v_up_err);
  mean_and_error(v_dn, out.v_dn, out.v_dn_err);
  mean_and_error(phi_up, out.phi_up, out.phi_up_err);
  mean_and_error(phi_dn, out.phi_dn, out.phi_dn_err);
  out.phi_dn_far = estimate_of(far);
  out.phi_dn_near = estimate_of(near);
  out.phi_dn_rise = estimate_of(rise);
  return out;
}

}  // namespace silofill::lattice
