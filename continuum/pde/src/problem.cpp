#include "silofill/continuum/pde/problem.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "silofill/continuum/rt_equation.hpp"

namespace silofill::continuum::pde {

// The matrix closure's phi and S rows read h_{i-2}: one block more.
int Problem::bandwidth() const { return ((scheme == Scheme::upwind ? 2 : 3) + (matrix ? 1 : 0)) * m; }

std::vector<double> geometric_faces(double L, int N, double dx_wall) {
  if (!(dx_wall > 0) || dx_wall * N >= L)
    throw std::invalid_argument("continuum.dx_wall: a geometric grid needs 0 < dx_wall < L/N");
  // Growth factor q > 1 with dx_wall (q^N - 1)/(q - 1) = L, by bisection on ln q (monotone).
  auto length = [&](double q) { return dx_wall * std::expm1(N * std::log(q)) / (q - 1.0); };
  double lo = 1.0 + 1e-15, hi = 2.0;
  while (length(hi) < L) hi = 1.0 + 2.0 * (hi - 1.0);
  for (int it = 0; it < 200 && hi - lo > 1e-16 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (length(mid) < L ? lo : hi) = mid;
  }
  const double q = 0.5 * (lo + hi);
  std::vector<double> xf(static_cast<std::size_t>(N) + 1, 0.0);
  double w = dx_wall;
  for (int i = 1; i <= N; ++i, w *= q)
    xf[static_cast<std::size_t>(i)] = xf[static_cast<std::size_t>(i) - 1] + w;
  // Scale the round-off away so that the last face is exactly L.
  const double scale = L / xf.back();
  for (double& x : xf) x *= scale;
  xf.back() = L;
  return xf;
}

Problem make_problem(const TheoryParams& t, const PdeParams& d) {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (d.N < 4) fail("continuum.N: at least 4 cells");
  Problem p;
  p.N = d.N;
  if (d.grid == Grid::uniform) {
    p.xf.resize(static_cast<std::size_t>(d.N) + 1);
    for (int i = 0; i <= d.N; ++i) p.xf[static_cast<std::size_t>(i)] = t.L * i / d.N;
  } else {
    p.xf = geometric_faces(t.L, d.N, d.dx_wall);
  }
  for (int i = 0; i < d.N; ++i) {
    const double a = p.xf[static_cast<std::size_t>(i)], b = p.xf[static_cast<std::size_t>(i) + 1];
    p.xc.push_back(0.5 * (a + b));
    p.dx.push_back(b - a);
  }
  p.L = t.L;
  p.Q = t.Q;
  p.v0 = t.v0;
  p.gamma = t.gamma;
  p.theta_rep = t.theta_rep;
  p.lambda = t.lambda;
  p.slope = t.slope;
  p.scheme = d.scheme;
  p.advection = d.advection;
  p.exchange = d.exchange;
  p.R_c = d.R_c;
  if (d.D < 0) fail("continuum.D: a diffusion coefficient cannot be negative");
  p.D = d.D;
  if (d.theta_max) {
    if (t.mixture && d.closure != Closure::matrix)
      fail("continuum.theta_max: spontaneous erosion of a mixture needs closure = \"matrix\" (the eroded "
           "composition is that of the surface layer, which closures A and B do not keep)");
    p.erosion = true;
    p.theta_max = *d.theta_max;
    p.erosion_rate = d.erosion_rate;
  }
  if (!(d.kink_width > 0)) fail("continuum.kink_width: must be > 0");
  p.kink_width = d.kink_width;
  if (t.mixture) {
    p.species = 2;
    p.Q_s = {t.mixture->Q_up, t.mixture->Q_dn};
    p.Q = t.mixture->Q_up + t.mixture->Q_dn;
    p.theta_s = {t.mixture->theta_up, t.mixture->theta_dn};
    p.normalised = d.closure == Closure::A || (d.closure == Closure::matrix && d.matrix.thick);
    if (d.exchange == Exchange::pinned) fail("continuum.exchange: \"pinned\" is for one species only");
    if (d.closure == Closure::matrix) {
      p.matrix = true;
      const char* names[2] = {"up", "dn"};
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          p.matrix_gamma[a][b] = d.matrix.gamma[a][b].value_or(t.gamma);
          p.matrix_theta[a][b] = d.matrix.theta[a][b].value_or(p.theta_s[static_cast<std::size_t>(a)]);
          if (!(p.matrix_gamma[a][b] >= 0))
            fail(std::string("continuum.gamma_") + names[a] + "_" + names[b] + ": must be >= 0");
        }
      if (!(d.matrix.active_layer > 0)) fail("continuum.active_layer: must be > 0");
      p.active_layer = d.matrix.active_layer;
      p.phi_feed = t.mixture->Q_up / (t.mixture->Q_up + t.mixture->Q_dn);
      p.buried_phi.assign(static_cast<std::size_t>(d.N), p.phi_feed);
    }
  } else {
    p.species = 1;
    p.Q_s = {t.Q};
    p.normalised = t.flow == FlowModel::thick;
    p.theta_s = {p.normalised ? t.theta_n : t.theta_rep};
    if (p.normalised && !std::isfinite(t.theta_n)) fail("theory.theta_n: thick flow needs theta_n");
  }
  if (p.normalised && !(d.R_c > 0)) fail("continuum.R_c: thick flow and closure A need R_c > 0");
  if (!(p.Q > 0)) fail("silo.Q: the PDE needs a positive feed");
  // Hard case: lambda > 0 in the non-conservative form puts a turning point x* = kappa (1 - ln kappa) L
  // into the silo (physics.md §2.2): below it v(theta) would be negative and the minus-form R_t equation
  // has no root. With the exchange pinned to Q/L every cell, the wall cell included, loses Q/L whatever
  // reaches it, so there is no steady state at all; CVODE would only fail with a convergence or
  // constraint flag. Say so up front.
  if (d.advection == Advection::nonconservative && d.exchange == Exchange::pinned && t.lambda > 0) {
    const RtProblem rt{p.Q, t.L, t.v0, t.lambda, t.gamma, RtForm::minus};
    fail(
        "theory.lambda: lambda > 0 with the non-conservative form and the pinned exchange has no steady "
        "state: the rolling speed vanishes at the turning point x* = " +
        std::to_string(rt_turning_point_x(rt)) + " (no R_t root below it); use lambda <= 0");
  }
  p.m = 1 + p.species + (p.matrix ? 2 : 0);
  return p;
}

}  // namespace silofill::continuum::pde
