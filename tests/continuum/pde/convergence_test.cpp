// Observed order of accuracy on a manufactured solution (issue 4 item 4). One species, thin flow,
// conservative advection with the velocity correction v(theta) = v0 + lambda (theta - theta_rep), so that
// every piece of the discretisation is exercised: the reconstruction of R at the faces, the face velocity
// from the slope between two cells, the exchange slope upwinded toward the far wall (MUSCL: plus its
// limited gradient), the inflow flux at x = L and the co-moving frame. The exact solution, xi = x/L,
//
//   R*(x, t)     = (Q/v0) xi^3 (1 + eps (1 - xi) sin(omega t))
//   theta*(x, t) = theta_rep - A(t) (e^(1 - xi) - 1)/(e - 1),   A(t) = A0 (1 + eps sin(omega t))
//   h*(x, t)     = theta_rep x - A(t) L (e - e^(1 - xi) - xi)/(e - 1)        (h*_x = theta*)
//
// is smooth and strictly monotone in x on (0, L] (no extremum for the limiters to clip except R*'s
// double zero at the far wall), keeps v*(L) R*(L) = Q for the inflow condition, and keeps v* >= 0.8 v0 > 0
// (the cut at v = 0 is never active). R* ~ x^3 at the wall makes the wall cell's model (it deposits what
// reaches it, a boundary [CHOICE] with no continuum counterpart) consistent to O(dx^2): its inflow is
// ~dx^3 and the h perturbations it could emit travel uphill at gamma R ~ x^3. The source
//
//   s_R = R*_t - (v* R*)_x + Gamma*,   s_h = h*_t - Gamma*,   Gamma* = gamma (theta_rep - theta*) R*
//
// is added as its value at the cell centres (the midpoint rule: second order for cell averages), and the
// state starts from the exact values at the centres. After one transit time (T = L/v0: the inflow
// boundary's error has swept the whole silo) the error at the centres is measured in the discrete L1 norm
// on 0.2 L <= x <= 0.9 L, away from the wall, and for MUSCL also in the largest error on 0.6 L <= x <= L,
// the pouring cell included. The time integration (CVODE BDF, rtol 1e-10) contributes ~1e-9, far below the space error at
// the finest grid.
//
// MUSCL's pouring cell (issue 18 item 3). Until 2026-12-20 that cell had two first-order pieces: it passed
// its own value R_{N-1} on as its outflow face value, and its exchange took the slope of its left face, not
// of its centre. The first made R converge at 2.07-2.15 in L1 here (R 5.4e-4, 1.3e-4, 2.9e-5 at N = 50, 100,
// 200: that cell's error carried down the pile), and first order in the largest error on the pouring side
// (0.98, 0.99). With the one-sided gradient for the face value R was at 1.85, 1.79 (1.46-1.52 on 0.2-0.4 L,
// which first looked like the limiter's) and 1.27, 1.18 in the largest error; with the slope extrapolated
// to the centre as well (cell_angle.hpp): L1 2.03, 2.01, largest 2.10, 2.04 on the window, 1.83, 1.84 on
// the pouring side, errors R 1.1e-4, 2.8e-5, 6.9e-6 and h 2.7e-5, 6.7e-6, 1.7e-6, in 541-904 steps instead
// of 3984-11 352.
//
// What this does not cover: the wall cell. It deposits whatever flux reaches it, so the scheme's absolute
// error in R near the wall (~1e-2 at N = 50, carried there from upstream, while R* ~ 1e-6) becomes an
// O(1) deposition rate in one cell, an h bump grows at the wall and, after ~1.3 transit times, CVODE
// stalls in steps of ~1e-9 at N >= 100 (so T = L/v0 here, not longer). With R* ~ x instead of x^3 MUSCL
// did not even finish T = L/2v0 within 30 s. The bump stays near the wall (h signals travel uphill at gamma R
// ~ x^3) and does not reach the measured window by T.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "silofill/continuum/pde/run.hpp"

namespace silofill::continuum::pde {
namespace {

struct Manufactured {
  double L = 1, Q = 1, v0 = 1, gamma = 1, theta_rep = 1, lambda = 0.5;
  double A0 = 0.3, eps = 0.2, omega = 3.0;
  static constexpr double e = M_E;

  double A(double t) const { return A0 * (1 + eps * std::sin(omega * t)); }
  double dA(double t) const { return A0 * eps * omega * std::cos(omega * t); }
  double R(double x, double t) const {
    const double xi = x / L;
    return Q / v0 * xi * xi * xi * (1 + eps * (1 - xi) * std::sin(omega * t));
  }
  double R_t(double x, double t) const {
    const double xi = x / L;
    return Q / v0 * xi * xi * xi * eps * (1 - xi) * omega * std::cos(omega * t);
  }
  double R_x(double x, double t) const {
    const double xi = x / L, c = eps * std::sin(omega * t);
    return Q / (v0 * L) * xi * xi * (3 * (1 + c * (1 - xi)) - c * xi);
  }
  double theta(double x, double t) const { return theta_rep - A(t) * (std::exp(1 - x / L) - 1) / (e - 1); }
  double theta_x(double x, double t) const { return A(t) * std::exp(1 - x / L) / ((e - 1) * L); }
  double h(double x, double t) const {
    const double xi = x / L;
    return theta_rep * x - A(t) * L * (e - std::exp(1 - xi) - xi) / (e - 1);
  }
  double h_t(double x, double t) const {
    const double xi = x / L;
    return -dA(t) * L * (e - std::exp(1 - xi) - xi) / (e - 1);
  }
  double v(double x, double t) const { return v0 + lambda * (theta(x, t) - theta_rep); }
  double Gamma(double x, double t) const { return gamma * (theta_rep - theta(x, t)) * R(x, t); }

  TheoryParams theory() const {
    TheoryParams t;
    t.L = L;
    t.Q = Q;
    t.v0 = v0;
    t.gamma = gamma;
    t.theta_rep = theta_rep;
    t.lambda = lambda;
    return t;
  }

  Source source() const {
    return [m = *this](double t, const Problem& p, const double*, double* f) {
      for (int i = 0; i < p.N; ++i) {
        const double x = p.xc[static_cast<std::size_t>(i)];
        const double flux_x = m.lambda * m.theta_x(x, t) * m.R(x, t) + m.v(x, t) * m.R_x(x, t);
        f[p.R_index(i, 0)] += m.R_t(x, t) - flux_x + m.Gamma(x, t);
        f[p.h_index(i)] += m.h_t(x, t) - m.Gamma(x, t);
      }
    };
  }
};

struct Error {
  double R = 0, h = 0;          // L1 over the window, relative to Q/v0 and to A0 L
  double R_max = 0, h_max = 0;  // the largest over the window, likewise
};

struct Window {
  double lo = 0.2, hi = 0.9;  // in units of L
};

Error error_at(const Manufactured& m, Scheme scheme, int N, double T, Window w) {
  PdeParams d;
  d.N = N;
  d.scheme = scheme;
  d.rtol = 1e-10;
  d.atol = 1e-13;
  d.sample_interval = T;
  const Problem p = make_problem(m.theory(), d);
  std::vector<double> y0(static_cast<std::size_t>(p.size()));
  for (int i = 0; i < N; ++i) {
    const double x = p.xc[static_cast<std::size_t>(i)];
    y0[static_cast<std::size_t>(p.h_index(i))] = m.h(x, 0);
    y0[static_cast<std::size_t>(p.R_index(i, 0))] = m.R(x, 0);
  }
  RunOptions o;
  o.stop_when_steady = false;
  o.t_end = T;
  o.source = m.source();
  const RunResult r = run(m.theory(), d, o, &y0);
  std::printf("  %s N = %d: %ld steps, %ld error test failures, %.3f s\n", to_string(scheme).data(), N,
              r.stats.steps, r.stats.error_test_fails, r.wall_seconds);
  EXPECT_TRUE(r.finite);
  EXPECT_EQ(r.t, T);
  Error e;
  double width = 0;
  for (int i = 0; i < N; ++i) {
    const double x = p.xc[static_cast<std::size_t>(i)];
    if (x < w.lo * m.L || x > w.hi * m.L) continue;
    const double dx = p.dx[static_cast<std::size_t>(i)];
    const double yh = r.y[static_cast<std::size_t>(p.h_index(i))];  // h - Q t/L
    const double eR = std::abs(r.y[static_cast<std::size_t>(p.R_index(i, 0))] - m.R(x, T));
    const double eh = std::abs(yh + m.Q * T / m.L - m.h(x, T));
    e.R += eR * dx;
    e.h += eh * dx;
    e.R_max = std::max(e.R_max, eR / (m.Q / m.v0));
    e.h_max = std::max(e.h_max, eh / (m.A0 * m.L));
    width += dx;
  }
  e.R /= width * m.Q / m.v0;
  e.h /= width * m.A0 * m.L;
  return e;
}

struct Orders {
  Error e[3];
  double R[2], h[2];          // from the L1 errors
  double R_max[2], h_max[2];  // from the largest errors
};

Orders orders(Scheme scheme, int N, Window w = {}) {
  const Manufactured m;
  Orders o;
  for (int k = 0; k < 3; ++k) o.e[k] = error_at(m, scheme, N << k, m.L / m.v0, w);
  for (int k = 0; k < 2; ++k) {
    o.R[k] = std::log2(o.e[k].R / o.e[k + 1].R);
    o.h[k] = std::log2(o.e[k].h / o.e[k + 1].h);
    o.R_max[k] = std::log2(o.e[k].R_max / o.e[k + 1].R_max);
    o.h_max[k] = std::log2(o.e[k].h_max / o.e[k + 1].h_max);
  }
  for (int k = 0; k < 3; ++k)
    std::printf("  %s N = %d: L1 error R %.3e, h %.3e\n", to_string(scheme).data(), N << k, o.e[k].R,
                o.e[k].h);
  std::printf("  observed orders on %.1f-%.1f L: L1 R %.3f %.3f, h %.3f %.3f; max R %.3f %.3f, h %.3f %.3f\n",
              w.lo, w.hi, o.R[0], o.R[1], o.h[0], o.h[1], o.R_max[0], o.R_max[1], o.h_max[0], o.h_max[1]);
  return o;
}

// The bound for the first-order scheme, on both pairs of N = 50, 100, 200 (measured ~0.97-1.0).
TEST(PdeConvergence, UpwindIsFirstOrderOnManufacturedSolution) {
  const Orders o = orders(Scheme::upwind, 50);
  for (int k = 0; k < 2; ++k) {
    EXPECT_GE(o.R[k], 0.9) << k;
    EXPECT_GE(o.h[k], 0.9) << k;
  }
}

// The bound for the limited second-order scheme, on both pairs of N = 50, 100, 200: R and h in L1 on
// the window (measured 2.03, 2.01 and 2.00, 2.00), and the largest error of R on the pouring side, its
// boundary cell included (measured 1.83, 1.84; 0.98, 0.99 before the fixes at the top of the file).
TEST(PdeConvergence, LimitedMusclIsSecondOrderOnManufacturedSolution) {
  const Orders whole = orders(Scheme::muscl, 50);
  const Orders pouring_side = orders(Scheme::muscl, 50, Window{0.6, 1.0});
  for (int k = 0; k < 2; ++k) {
    EXPECT_GE(whole.R[k], 1.8) << k;
    EXPECT_GE(whole.h[k], 1.8) << k;
    EXPECT_GE(pouring_side.R_max[k], 1.8) << k;
  }
}

}  // namespace
}  // namespace silofill::continuum::pde
