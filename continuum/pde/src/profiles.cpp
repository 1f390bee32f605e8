#include "silofill/continuum/pde/profiles.hpp"

#include <array>
#include <cmath>

#include "silofill/continuum/pde/cell_angle.hpp"
#include "silofill/continuum/pde/terms.hpp"

namespace silofill::continuum::pde {

PdeProfiles profiles(const Problem& p, const std::vector<double>& y) {
  PdeProfiles out;
  const bool faces = p.scheme == Scheme::upwind;
  out.located = faces ? "faces" : "centres";
  auto h = [&](int i) { return y[static_cast<std::size_t>(p.h_index(i))]; };
  auto hs = [&](int i) {
    const std::array<int, 4> st = cell_angle_stencil(p, i);
    return std::array<double, 4>{y[static_cast<std::size_t>(st[0])], y[static_cast<std::size_t>(st[1])],
                                 y[static_cast<std::size_t>(st[2])], y[static_cast<std::size_t>(st[3])]};
  };
  const int last = p.N - 1;
  const double h_L = h(last) + face_slope(p, last, h(last - 1), h(last)) * (p.L - p.xc.back());
  std::vector<double> rates(static_cast<std::size_t>(p.N * p.species));
  exchange_rates(p, y.data(), rates.data());
  // MUSCL's cell 1 reconstructs at first order (its left neighbour is the wall cell, and its exchange takes
  // its left face's slope): its values belong to its face x_{1/2}, not its centre, so it is left out.
  for (int i = faces ? 1 : 2; i < p.N; ++i) {
    const auto iz = static_cast<std::size_t>(i);
    out.x.push_back(faces ? p.xf[iz] : p.xc[iz]);
    out.h.push_back((faces ? 0.5 * (h(i - 1) + h(i)) : h(i)) - h_L);
    double R = 0;
    for (int s = 0; s < p.species; ++s) R += y[static_cast<std::size_t>(p.R_index(i, s))];
    const std::array<double, 4> hh = hs(i);
    const double theta = p.exchange == Exchange::pinned ? pinned_angle(p, R) : cell_angle(p, i, hh.data());
    out.theta.push_back(theta);
    out.R.push_back(R);
    out.v.push_back(std::max(p.velocity(theta), 0.0));
    if (p.species == 2) {
      out.R_up.push_back(y[static_cast<std::size_t>(p.R_index(i, 0))]);
      out.R_dn.push_back(y[static_cast<std::size_t>(p.R_index(i, 1))]);
      const double g_up = rates[iz * 2], g_dn = rates[iz * 2 + 1];
      // physics.md §3 case 11: where (almost) nothing deposits the composition is 0/0: NaN, not noise.
      const bool defined = std::abs(g_up + g_dn) > kDepositFloor * p.Q / p.L;
      out.phi_up.push_back(defined ? g_up / (g_up + g_dn) : std::nan(""));
      out.phi_dn.push_back(defined ? g_dn / (g_up + g_dn) : std::nan(""));
    }
  }
  return out;
}

}  // namespace silofill::continuum::pde
