// The discretised surface-flow problem (physics.md §2): the finite-volume grid on [0, L], the layout of
// the unknowns and every physical parameter a term needs, resolved once from a scene.
//
// Unknowns, interleaved per cell i = 0..N-1 (so that the Jacobian is banded):
//   y[i m]         = h_i - Q t / L   the static height in the co-moving frame (hard case 15)
//   y[i m + 1 + s] = R_{s,i}         the rolling layer of species s (s = 0 alone, or up = 0, dn = 1)
//   y[i m + 3]     = phi_i           closure = matrix only: the up fraction of the active surface layer
//   y[i m + 4]     = S_i             closure = matrix only: up grains below the active layer (a history,
//                                    not part of the steady criterion; per-species mass balance)
// with m = 1 + species (+ 2 for the matrix). Cell 0 touches the far wall (x = 0), cell N-1 the pouring wall (x = L).
//
// Where things live (physics.md §3 case 18): with the upwind scheme R_i is the value carried through the
// left face x_{i-1/2} (flux v R_i), and the exchange slope of cell i is (h_i - h_{i-1})/(x_i - x_{i-1}),
// also a value at that face, so both compare with the closed forms at x_{i-1/2}. The wall cell has no left
// neighbour and no outflow: what reaches it deposits there (exchange.cpp, a [CHOICE]).
#pragma once

#include <cmath>
#include <vector>

#include "silofill/continuum/pde/pde_params.hpp"
#include "silofill/continuum/theory_params.hpp"

namespace silofill::continuum::pde {

struct Problem {
  // grid
  int N = 0;
  std::vector<double> xf;  // faces, N + 1, xf[0] = 0, xf[N] = L
  std::vector<double> xc;  // centres, N
  std::vector<double> dx;  // widths, N

  // layout
  int species = 1;
  int m = 2;  // unknowns per cell
  int h_index(int i) const { return i * m; }
  int R_index(int i, int s) const { return i * m + 1 + s; }
  int phi_index(int i) const { return i * m + 3; }
  int S_index(int i) const { return i * m + 4; }
  int size() const { return N * m; }
  int bandwidth() const;  // the same below and above the diagonal

  // physics
  double L = 0, Q = 0, v0 = 0, gamma = 0, theta_rep = 0, lambda = 0;
  std::vector<double> Q_s;      // feed per species (sums to Q)
  std::vector<double> theta_s;  // the angle each species deposits below: theta_rep, theta_n, theta_up/dn
  bool normalised = false;      // thick flow / closure A: the exchange is divided by max(R, R_c)
  double R_c = 0;
  SlopeModel slope = SlopeModel::linear;
  Scheme scheme = Scheme::upwind;
  Advection advection = Advection::conservative;
  Exchange exchange = Exchange::dynamic;
  double D = 0;                  // diffusion of the rolling layer (BCRE); 0: the term is not evaluated
  bool erosion = false;          // spontaneous erosion above theta_max (BCRE)
  double theta_max = 0;          // its threshold
  double erosion_rate = 0;       // e: height per update step per radian above theta_max
  double kink_width = 0;         // the rounding of the thresholds (smooth_ramp)

  // closure = matrix: entries [a][b] for rolling a on static b, the active layer, and the composition of
  // what lies below it (the stratigraphy's top layer, held fixed over one integrator step by run.cpp)
  bool matrix = false;
  double matrix_gamma[2][2] = {{0, 0}, {0, 0}};
  double matrix_theta[2][2] = {{0, 0}, {0, 0}};
  double active_layer = 1.0;
  double phi_feed = 0.5;            // Q_up / Q: the composition of the initial active layer
  std::vector<double> buried_phi;   // N: up fraction just below the active layer

  // The rolling velocity v(theta) = v0 + lambda (theta - theta_rep).
  template <class T>
  T velocity(const T& theta) const {
    return v0 + lambda * (theta - theta_rep);
  }
  // The angle of a slope dh/dx: theta = dh/dx (linear) or arctan(dh/dx) (tangent); hard case 9.
  template <class T>
  T angle(const T& dhdx) const {
    using std::atan;  // Dual<K> finds its own by argument-dependent lookup
    if (slope == SlopeModel::tangent) return atan(dhdx);
    return dhdx;
  }
};

// Throws std::invalid_argument naming the parameter when the combination cannot be discretised.
Problem make_problem(const TheoryParams& theory, const PdeParams& pde);

// Face positions of a geometric grid with first cell dx_wall; throws when dx_wall N >= L.
std::vector<double> geometric_faces(double L, int N, double dx_wall);

}  // namespace silofill::continuum::pde
