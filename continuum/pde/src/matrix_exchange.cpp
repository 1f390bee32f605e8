// The general collision matrix of two species (physics.md §2.3), with an active surface layer and the
// stratigraphy below it. A rolling grain of species a meets the static surface, of up fraction phi (the
// active layer, an unknown per cell), and so a static grain of species b with probability Phi_b:
//
//   capture        (theta < theta_ab): the rolling a stops,      Gamma_a += g_ab Phi_b R_a S(theta_ab -
//   theta) amplification  (theta > theta_ab): it dislodges the static b, Gamma_b -= g_ab Phi_b R_a S(theta -
//   theta_ab)
//
// each divided by max(R, R_c) when the matrix is thick (as closure A), with S the positive part rounded
// over kink_width (physics.md §3 case 12). With spontaneous erosion on, the surface also loses
// e S(theta - theta_max) in its own composition. The wall cell deposits everything that reaches it, as in
// exchange.cpp.
//
// The active layer (thickness delta) mixes what arrives: d(delta phi)/dt = Gamma_up - phi_src sum Gamma,
// where what passes between it and the pile below has the layer's own composition while the pile grows
// (phi_src = phi) and the buried composition while it is eroded (phi_src = buried_phi, the stratigraphy's
// top layer, held fixed over an integrator step by run.cpp). S, the up grains below the active layer,
// integrates phi_src sum Gamma, so that the up grains in the static phase, S + delta (phi - phi_feed), and
// those rolling add up to Q_up t: the per-species mass balance.
//
// The preset (every entry absent: g_ab = gamma, theta_ab = theta_a) gives capture gamma (theta_a - theta)
// R_a for theta < theta_a whatever the surface: closure A (thick) or B (thin) wherever neither species is
// eroded. Where theta > theta_a the matrix erodes the static surface's composition, the closures the
// rolling species' own.
#include <algorithm>
#include <array>

#include "silofill/continuum/pde/cell_angle.hpp"
#include "silofill/continuum/pde/stencil.hpp"
#include "silofill/continuum/pde/terms.hpp"

namespace silofill::continuum::pde {
namespace {

// a = {h_{i-2}, h_{i-1}, h_i, h_{i+1}, R_up, R_dn, phi} of cell i.
template <class T>
std::array<T, 2> rates(const Problem& p, int i, const std::array<T, 7>& a) {
  const T Ru = positive_part(a[4]), Rd = positive_part(a[5]);
  if (i == 0) return {p.v0 * Ru / p.dx[0], p.v0 * Rd / p.dx[0]};
  const T theta = cell_angle(p, i, a.data());
  T phi = a[6];
  if (value(phi) < 0.0) phi = T(0.0);
  if (value(phi) > 1.0) phi = T(1.0);
  const std::array<T, 2> Phi{phi, 1.0 - phi}, R{Ru, Rd};
  const T norm = p.normalised ? max_of(Ru + Rd, p.R_c) : T(1.0);
  std::array<T, 2> g{T(0.0), T(0.0)};
  for (std::size_t s = 0; s < 2; ++s)
    for (std::size_t b = 0; b < 2; ++b) {
      const T meet = p.matrix_gamma[s][b] * Phi[b] * R[s] / norm;
      const double theta_ab = p.matrix_theta[s][b];
      g[s] = g[s] + meet * smooth_ramp(theta_ab - theta, p.kink_width);
      g[b] = g[b] - meet * smooth_ramp(theta - theta_ab, p.kink_width);
    }
  if (p.erosion) {
    const T e = p.erosion_rate * smooth_ramp(theta - p.theta_max, p.kink_width);
    g[0] = g[0] - e * Phi[0];
    g[1] = g[1] - e * Phi[1];
  }
  return g;
}

// What passes from the active layer into the pile below (negative: from the pile into the layer), up part.
template <class T>
T passed_up(const Problem& p, int i, const std::array<T, 7>& a) {
  const std::array<T, 2> g = rates(p, i, a);
  const T total = g[0] + g[1];
  if (value(total) >= 0.0) return a[6] * total;
  return p.buried_phi[static_cast<std::size_t>(i)] * total;
}

std::array<int, 7> stencil(const Problem& p, int i) {
  const std::array<int, 4> h = cell_angle_stencil(p, i);
  return {h[0], h[1], h[2], h[3], p.R_index(i, 0), p.R_index(i, 1), p.phi_index(i)};
}

template <class Sink>
void matrix_term(const Problem& p, Sink& sink) {
  const double inv_delta = 1.0 / p.active_layer;
  for (int i = 0; i < p.N; ++i) {
    sink.constant(p.h_index(i), -p.Q / p.L);
    const std::array<int, 7> cols = stencil(p, i);
    sink.emit(cols, [&](const auto& a) { return rates(p, i, a)[0]; },
              {{p.h_index(i), 1.0}, {p.R_index(i, 0), -1.0}, {p.phi_index(i), inv_delta}});
    sink.emit(cols, [&](const auto& a) { return rates(p, i, a)[1]; },
              {{p.h_index(i), 1.0}, {p.R_index(i, 1), -1.0}});
    sink.emit(cols, [&](const auto& a) { return passed_up(p, i, a); },
              {{p.phi_index(i), -inv_delta}, {p.S_index(i), 1.0}});
  }
}

}  // namespace

void f_matrix_exchange(const Problem& p, const double* y, double* f) {
  RhsSink sink{y, f};
  matrix_term(p, sink);
}

void J_matrix_exchange(const Problem& p, const double* y, SUNMatrix J) {
  JacobianSink sink{y, J};
  matrix_term(p, sink);
}

void matrix_exchange_rates(const Problem& p, const double* y, double* gamma_out) {
  for (int i = 0; i < p.N; ++i) {
    const std::array<int, 7> cols = stencil(p, i);
    std::array<double, 7> a;
    for (std::size_t j = 0; j < 7; ++j) a[j] = y[cols[j]];
    const std::array<double, 2> g = rates(p, i, a);
    gamma_out[2 * i] = g[0];
    gamma_out[2 * i + 1] = g[1];
  }
}

}  // namespace silofill::continuum::pde
