// The angle that enters the exchange of cell i, upwinded toward the far wall (physics.md §3 case 3): h
// perturbations travel uphill (toward +x) at gamma R, so the slope of cell i is taken from its far-wall
// side, (h_i - h_{i-1})/(x_i - x_{i-1}). A downwind slope is unstable with every integrator; a centred one
// oscillates near the pouring wall. The second-order scheme adds to that upwind face value a
// minmod-limited gradient of the face slopes, evaluated at the cell centre.
#pragma once

#include <algorithm>
#include <array>

#include "silofill/continuum/pde/dual.hpp"
#include "silofill/continuum/pde/problem.hpp"

namespace silofill::continuum::pde {

// Indices of h_{i-2}, h_{i-1}, h_i, h_{i+1}, clamped to the grid (a clamped entry is never read).
inline std::array<int, 4> cell_angle_stencil(const Problem& p, int i) {
  auto c = [&](int j) { return p.h_index(std::clamp(j, 0, p.N - 1)); };
  return {c(i - 2), c(i - 1), c(i), c(i + 1)};
}

// Slope between the centres of cells j-1 and j (1 <= j <= N-1), from h_{j-1}, h_j.
template <class T>
T face_slope(const Problem& p, int j, const T& h_left, const T& h_right) {
  return (h_right - h_left) / (p.xc[j] - p.xc[j - 1]);
}

// dh/dx of cell i from h = {h_{i-2}, h_{i-1}, h_i, h_{i+1}} (entries as in cell_angle_stencil).
template <class T>
T cell_slope(const Problem& p, int i, const T* h) {
  if (i == 0) return face_slope(p, 1, h[2], h[3]);  // the wall cell (non-conservative v) takes cell 1's
  const T s0 = face_slope(p, i, h[1], h[2]);
  if (p.scheme == Scheme::upwind || i < 2) return s0;
  auto mid = [&](int j) { return 0.5 * (p.xc[j - 1] + p.xc[j]); };  // where face slope j is centred
  const T sm = face_slope(p, i - 1, h[0], h[1]);
  // MUSCL's pouring cell: the slopes of its two faces on the left, extrapolated to its centre. s0 alone is
  // the slope at its left face, an O(dx) error in theta there that the rolling layer carries down the whole
  // pile (issue 18 item 3: R's order 1.8 instead of 2 on the manufactured solution, 1.2 in the largest
  // error near the pouring wall).
  if (i == p.N - 1) return s0 + (s0 - sm) / (mid(i) - mid(i - 1)) * (p.xc[i] - mid(i));
  const T sp = face_slope(p, i + 1, h[2], h[3]);
  const T d = minmod((sp - s0) / (mid(i + 1) - mid(i)), (s0 - sm) / (mid(i) - mid(i - 1)));
  return s0 + d * (p.xc[i] - mid(i));
}

template <class T>
T cell_angle(const Problem& p, int i, const T* h) {
  return p.angle(cell_slope(p, i, h));
}

// With the exchange pinned to Q/L the angle follows from R: gamma (theta_rep - theta) R = Q/L.
template <class T>
T pinned_angle(const Problem& p, const T& R) {
  return p.theta_rep - p.Q / (p.gamma * p.L * max_of(R, 1e-300));
}

}  // namespace silofill::continuum::pde
