// The exchange between the rolling and the static phase, cell by cell (physics.md §2.1, §2.3):
//
//   Gamma_s = gamma (theta_s - theta_i) R_s            thin flow (BdG), closure B
//   Gamma_s = gamma (theta_s - theta_i) R_s / max(R, R_c)   thick flow with the crossover, closure A
//
// with theta_s = theta_rep (thin), theta_n (thick) or theta_up/theta_dn, R = sum_s R_s, and theta_i the
// cell angle upwinded toward the far wall (cell_angle.hpp). Below R_c the thick exchange is proportional to
// R, so an empty cell exchanges nothing and mass is conserved (hard case 10). R enters as max(R, 0), so a
// small negative excursion of the integrator never deposits negative grains. Gamma < 0 (theta > theta_s) is
// erosion by the rolling grains. dh/dt gets sum_s Gamma_s - Q/L: the co-moving frame h - Q t/L, in which a
// steady state is a fixed point and 1e7 steps of growth cost no precision (hard case 15).
//
// The wall cell (i = 0) has no outflow: the grains that reach it deposit there, Gamma_s = v0 R_s / dx_0
// (the rate at which they would have rolled on). Its steady state is R_0 = Q x_{1/2}/(v0 L), the flux
// through its face over v0, for every exchange model; a slope-driven rule there would let thick flow
// (Gamma independent of R) pile rolling grains up in the wall cell forever.
//
// Exchange::pinned replaces Gamma_s by Q_s/L (the setting of the implicit R_t equation).
#include <array>

#include "silofill/continuum/pde/cell_angle.hpp"
#include "silofill/continuum/pde/stencil.hpp"
#include "silofill/continuum/pde/terms.hpp"

namespace silofill::continuum::pde {
namespace {

// Kernel of Gamma_s in cell i; a = {h_{i-2}, h_{i-1}, h_i, h_{i+1}, R_{0,i}, R_{1,i}} (R_1 = R_0 alone).
template <class T>
T gamma_kernel(const Problem& p, int i, int s, const std::array<T, 6>& a) {
  if (i == 0) return p.v0 * positive_part(a[4 + static_cast<std::size_t>(s)]) / p.dx[0];
  const T theta = cell_angle(p, i, a.data());
  const T Rs = positive_part(a[4 + static_cast<std::size_t>(s)]);
  T rate = p.gamma * (p.theta_s[static_cast<std::size_t>(s)] - theta) * Rs;
  if (p.normalised) {
    T R = positive_part(a[4]);
    if (p.species == 2) R = R + positive_part(a[5]);
    rate = rate / max_of(R, p.R_c);
  }
  return rate;
}

std::array<int, 6> stencil(const Problem& p, int i) {
  const std::array<int, 4> h = cell_angle_stencil(p, i);
  return {h[0], h[1], h[2], h[3], p.R_index(i, 0), p.R_index(i, p.species - 1)};
}

template <class Sink>
void exchange_term(const Problem& p, Sink& sink) {
  for (int i = 0; i < p.N; ++i) {
    sink.constant(p.h_index(i), -p.Q / p.L);
    for (int s = 0; s < p.species; ++s) {
      if (p.exchange == Exchange::pinned) {
        const double g = p.Q_s[static_cast<std::size_t>(s)] / p.L;
        sink.constant(p.h_index(i), g);
        sink.constant(p.R_index(i, s), -g);
        continue;
      }
      sink.emit(stencil(p, i), [&](const auto& a) { return gamma_kernel(p, i, s, a); },
                {{p.h_index(i), 1.0}, {p.R_index(i, s), -1.0}});
    }
  }
}

}  // namespace

void f_exchange(const Problem& p, const double* y, double* f) {
  RhsSink sink{y, f};
  exchange_term(p, sink);
}

void J_exchange(const Problem& p, const double* y, SUNMatrix J) {
  JacobianSink sink{y, J};
  exchange_term(p, sink);
}

void exchange_rates(const Problem& p, const double* y, double* gamma_out) {
  if (p.matrix) return matrix_exchange_rates(p, y, gamma_out);
  for (int i = 0; i < p.N; ++i)
    for (int s = 0; s < p.species; ++s) {
      const std::size_t k = static_cast<std::size_t>(i * p.species + s);
      if (p.exchange == Exchange::pinned) {
        gamma_out[k] = p.Q_s[static_cast<std::size_t>(s)] / p.L;
        continue;
      }
      const std::array<int, 6> cols = stencil(p, i);
      std::array<double, 6> a;
      for (std::size_t j = 0; j < 6; ++j) a[j] = y[cols[j]];
      gamma_out[k] = gamma_kernel(p, i, s, a);
    }
}

}  // namespace silofill::continuum::pde
