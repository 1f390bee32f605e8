// Advection of the rolling layer toward the far wall (physics.md §2.1), finite volumes:
//
//   conservative:     dR_i/dt += (J_{i+1/2} - J_{i-1/2}) / dx_i,  J = v(theta_face) R_face
//   non-conservative: dR_i/dt += v(theta_i) (R_{i+1/2} - R_{i-1/2}) / dx_i
//
// Grains roll toward -x, so the face value of R is taken from the pouring side (the cell to the right of
// the face): R_i itself (upwind), or R_i minus a minmod-limited gradient times the distance to the face
// (MUSCL). MUSCL's pouring cell has no right neighbour and takes the one-sided gradient toward its left
// neighbour, unlimited but the face value kept >= 0: taking R_{N-1} itself there, as until 2026-12-20, is
// first order and made the mixture's MUSCL steady state first order (issue 18 item 3). The wall cell's
// face carries no flux. Boundary conditions: inflow flux J_{N-1/2} = Q_s at x = L
// (the non-conservative form instead fixes the face value R = Q_s/v0, the paper's inflow condition,
// physics.md §3 case 8); zero flux J_{-1/2} = 0 at x = 0, so the wall cell only receives and deposits.
// The face velocity uses the slope between the two cells of the face; v is cut at 0 (grains never roll
// uphill). R enters as max(R, 0).
#include <algorithm>
#include <array>

#include "silofill/continuum/pde/cell_angle.hpp"
#include "silofill/continuum/pde/stencil.hpp"
#include "silofill/continuum/pde/terms.hpp"

namespace silofill::continuum::pde {
namespace {

// Value of R at the face x_{i-1/2}, reconstructed from cell i (the upwind side) with R_{i-1}, R_i, R_{i+1}
// (R_{i+1} unused in the pouring cell).
template <class T>
T face_R(const Problem& p, int i, const T& Rm, const T& R0, const T& Rp) {
  const T r0 = positive_part(R0);
  if (p.scheme == Scheme::upwind || i < 1) return r0;
  const T rm = positive_part(Rm);
  const T back = (r0 - rm) / (p.xc[i] - p.xc[i - 1]);
  if (i == p.N - 1) return positive_part(r0 - back * (p.xc[i] - p.xf[i]));
  const T rp = positive_part(Rp);
  const T sigma = minmod((rp - r0) / (p.xc[i + 1] - p.xc[i]), back);
  return r0 - sigma * (p.xc[i] - p.xf[i]);
}

template <class Sink>
void conservative_term(const Problem& p, int s, Sink& sink) {
  auto R = [&](int j) { return p.R_index(std::clamp(j, 0, p.N - 1), s); };
  for (int i = 1; i < p.N; ++i) {
    const std::array<int, 5> cols{p.h_index(i - 1), p.h_index(i), R(i - 1), R(i), R(i + 1)};
    auto flux = [&](const auto& a) {
      using T = std::decay_t<decltype(a[0])>;
      const T Rf = face_R(p, i, a[2], a[3], a[4]);
      const T theta =
          p.exchange == Exchange::pinned ? pinned_angle(p, Rf) : p.angle(face_slope(p, i, a[0], a[1]));
      return max_of(p.velocity(theta), 0.0) * Rf;
    };
    sink.emit(cols, flux,
              {{R(i), -1.0 / p.dx[static_cast<std::size_t>(i)]},
               {R(i - 1), 1.0 / p.dx[static_cast<std::size_t>(i - 1)]}});
  }
  sink.constant(R(p.N - 1), p.Q_s[static_cast<std::size_t>(s)] / p.dx.back());
}

template <class Sink>
void nonconservative_term(const Problem& p, int s, Sink& sink) {
  auto R = [&](int j) { return p.R_index(std::clamp(j, 0, p.N - 1), s); };
  const double R_inflow = p.Q_s[static_cast<std::size_t>(s)] / p.v0;
  for (int i = 0; i < p.N; ++i) {
    const std::array<int, 4> h = cell_angle_stencil(p, i);
    const std::array<int, 8> cols{h[0], h[1], h[2], h[3], R(i - 1), R(i), R(i + 1), R(i + 2)};
    auto rate = [&](const auto& a) {
      using T = std::decay_t<decltype(a[0])>;
      const T theta =
          p.exchange == Exchange::pinned ? pinned_angle(p, positive_part(a[5])) : cell_angle(p, i, a.data());
      const T upper = i == p.N - 1 ? T(R_inflow) : face_R(p, i + 1, a[5], a[6], a[7]);
      const T lower = i == 0 ? positive_part(a[5]) : face_R(p, i, a[4], a[5], a[6]);
      return max_of(p.velocity(theta), 0.0) * (upper - lower) / p.dx[static_cast<std::size_t>(i)];
    };
    sink.emit(cols, rate, {{R(i), 1.0}});
  }
}

template <class Sink>
void advection_term(const Problem& p, Sink& sink) {
  for (int s = 0; s < p.species; ++s) {
    if (p.advection == Advection::conservative)
      conservative_term(p, s, sink);
    else
      nonconservative_term(p, s, sink);
  }
}

}  // namespace

void f_advection(const Problem& p, const double* y, double* f) {
  RhsSink sink{y, f};
  advection_term(p, sink);
}

void J_advection(const Problem& p, const double* y, SUNMatrix J) {
  JacobianSink sink{y, J};
  advection_term(p, sink);
}

}  // namespace silofill::continuum::pde
