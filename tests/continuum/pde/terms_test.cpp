// The terms (terms.hpp): each Jacobian against central differences of its own right-hand side, the band
// covering every entry, and the conservation structure (advection telescopes to the inflow, the exchange
// moves grains between the phases) that the mass balance of the integration rests on.
#include "silofill/continuum/pde/terms.hpp"

#include <gtest/gtest.h>
#include <sunmatrix/sunmatrix_band.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "silofill/continuum/sundials_check.hpp"

namespace silofill::continuum::pde {
namespace {

struct Config {
  std::string name;
  Scheme scheme;
  Advection advection;
  double lambda;
  SlopeModel slope;
  FlowModel flow;
  bool mixture;
  Closure closure;
  Exchange exchange;
};

std::vector<Config> configs() {
  std::vector<Config> c;
  for (Scheme s : {Scheme::upwind, Scheme::muscl})
    for (Advection a : {Advection::conservative, Advection::nonconservative}) {
      c.push_back(
          {"thin", s, a, 0.0, SlopeModel::linear, FlowModel::thin, false, Closure::A, Exchange::dynamic});
      c.push_back({"thin-lambda-tan", s, a, 0.1, SlopeModel::tangent, FlowModel::thin, false, Closure::A,
                   Exchange::dynamic});
      c.push_back(
          {"thick", s, a, 0.0, SlopeModel::linear, FlowModel::thick, false, Closure::A, Exchange::dynamic});
      c.push_back(
          {"closure-A", s, a, 0.0, SlopeModel::linear, FlowModel::thin, true, Closure::A, Exchange::dynamic});
      c.push_back(
          {"closure-B", s, a, 0.0, SlopeModel::linear, FlowModel::thin, true, Closure::B, Exchange::dynamic});
      c.push_back(
          {"pinned", s, a, -0.2, SlopeModel::linear, FlowModel::thin, false, Closure::A, Exchange::pinned});
    }
  return c;
}

Problem problem_for(const Config& c, int N, Grid grid = Grid::uniform) {
  TheoryParams t;
  t.L = 20.0;
  t.theta_rep = 0.9;
  t.lambda = c.lambda;
  t.slope = c.slope;
  t.flow = c.flow;
  t.theta_n = 0.8;
  if (c.mixture) t.mixture = MixtureParams{0.1, 0.2, 0.95, 0.8, std::nullopt};
  PdeParams d;
  d.N = N;
  d.grid = grid;
  d.dx_wall = 0.05;
  d.scheme = c.scheme;
  d.advection = c.advection;
  d.closure = c.closure;
  d.exchange = c.exchange;
  d.R_c = 0.05;  // below the smallest R of the test state for half of the cells: both branches are met
  return make_problem(t, d);
}

// A rough but positive state: slopes near the angles, R between 0.02 and 0.4 (every minmod branch occurs).
std::vector<double> state(const Problem& p, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> y(static_cast<std::size_t>(p.size()));
  for (int i = 0; i < p.N; ++i) {
    y[static_cast<std::size_t>(p.h_index(i))] = 0.85 * p.xc[static_cast<std::size_t>(i)] + 0.3 * u(rng);
    for (int s = 0; s < p.species; ++s) y[static_cast<std::size_t>(p.R_index(i, s))] = 0.02 + 0.38 * u(rng);
  }
  return y;
}

using Rhs = void (*)(const Problem&, const double*, double*);
using Jac = void (*)(const Problem&, const double*, SUNMatrix);

void expect_jacobian_matches(const Problem& p, const std::vector<double>& y, Rhs f, Jac J,
                             const std::string& what) {
  SundialsContext ctx;
  MatrixPtr A(SUNBandMatrix(p.size(), p.bandwidth(), p.bandwidth(), ctx));
  SUNMatZero(A.get());
  J(p, y.data(), A.get());
  const std::size_t n = y.size();
  std::vector<double> fp(n), fm(n), yp = y;
  for (std::size_t j = 0; j < n; ++j) {
    // Central differences with a step of 1e-6 of the unknown's scale: truncation ~1e-12 relative,
    // round-off ~1e-16/1e-6 = 1e-10 of the row's magnitude; 1e-6 relative to the row scale separates
    // a right Jacobian from a wrong entry (a missing term is O(1)).
    const double step = 1e-6 * std::max(1.0, std::abs(y[j]));
    std::fill(fp.begin(), fp.end(), 0.0);
    std::fill(fm.begin(), fm.end(), 0.0);
    yp[j] = y[j] + step;
    f(p, yp.data(), fp.data());
    yp[j] = y[j] - step;
    f(p, yp.data(), fm.data());
    yp[j] = y[j];
    for (std::size_t i = 0; i < n; ++i) {
      const double fd = (fp[i] - fm[i]) / (2 * step);
      const long d = static_cast<long>(j) - static_cast<long>(i);
      const bool in_band = d <= p.bandwidth() && -d <= p.bandwidth();
      if (!in_band) {
        ASSERT_EQ(fd, 0.0) << what << ": entry outside the band at (" << i << ", " << j << ")";
        continue;
      }
      const double an = SM_ELEMENT_B(A.get(), static_cast<sunindextype>(i), static_cast<sunindextype>(j));
      ASSERT_NEAR(an, fd, 1e-6 * std::max(1.0, std::abs(fd))) << what << " at (" << i << ", " << j << ")";
    }
  }
}

TEST(PdeTerms, AdvectionJacobianMatchesDifferences) {
  for (const Config& c : configs())
    for (Grid g : {Grid::uniform, Grid::geometric}) {
      const Problem p = problem_for(c, 12, g);
      expect_jacobian_matches(p, state(p, 7), f_advection, J_advection,
                              "advection " + c.name + " " + std::string(to_string(c.scheme)) + " " +
                                  std::string(to_string(c.advection)) + " " + std::string(to_string(g)));
    }
}

TEST(PdeTerms, ExchangeJacobianMatchesDifferences) {
  for (const Config& c : configs())
    for (Grid g : {Grid::uniform, Grid::geometric}) {
      const Problem p = problem_for(c, 12, g);
      expect_jacobian_matches(
          p, state(p, 11), f_exchange, J_exchange,
          "exchange " + c.name + " " + std::string(to_string(c.scheme)) + " " + std::string(to_string(g)));
    }
}

// sum_i f_i dx_i over all unknowns: advection adds exactly the inflow Q, the exchange exactly -Q (the
// co-moving frame's -Q/L per cell); both for any state, which is why the integrated mass balance holds
// to round-off. Round-off of sums of ~30 terms of order 1: 1e-14.
TEST(PdeTerms, ConservativeTermsBalanceForAnyState) {
  for (const Config& c : configs()) {
    if (c.advection != Advection::conservative) continue;
    const Problem p = problem_for(c, 30, Grid::geometric);
    const std::vector<double> y = state(p, 3);
    std::vector<double> fa(y.size(), 0.0), fe(y.size(), 0.0);
    f_advection(p, y.data(), fa.data());
    f_exchange(p, y.data(), fe.data());
    double sa = 0, se = 0;
    for (int i = 0; i < p.N; ++i)
      for (int k = 0; k < p.m; ++k) {
        sa += fa[static_cast<std::size_t>(i * p.m + k)] * p.dx[static_cast<std::size_t>(i)];
        se += fe[static_cast<std::size_t>(i * p.m + k)] * p.dx[static_cast<std::size_t>(i)];
      }
    EXPECT_NEAR(sa, p.Q, 1e-14) << c.name;
    EXPECT_NEAR(se, -p.Q, 1e-14) << c.name;
  }
}

// The BCRE extras: diffusion (flux form) and spontaneous erosion above theta_max, one species, both
// schemes and grids. theta_max = 0.85 sits inside the test state's spread of cell angles (0.85 +- ~0.3/dx),
// and a rounding width of 0.2 puts cells on all three pieces of smooth_ramp.
Problem extras_problem(Scheme scheme, Grid grid) {
  TheoryParams t;
  t.L = 20.0;
  t.theta_rep = 0.9;
  PdeParams d;
  d.N = 12;
  d.grid = grid;
  d.dx_wall = 0.05;
  d.scheme = scheme;
  d.D = 0.7;
  d.theta_max = 0.85;
  d.erosion_rate = 0.3;
  d.kink_width = 0.2;
  return make_problem(t, d);
}

TEST(PdeTerms, DiffusionAndErosionJacobiansMatchDifferences) {
  for (Scheme s : {Scheme::upwind, Scheme::muscl})
    for (Grid g : {Grid::uniform, Grid::geometric}) {
      const Problem p = extras_problem(s, g);
      const std::string what = std::string(to_string(s)) + " " + std::string(to_string(g));
      expect_jacobian_matches(p, state(p, 5), f_diffusion, J_diffusion, "diffusion " + what);
      expect_jacobian_matches(p, state(p, 9), f_erosion, J_erosion, "erosion " + what);
    }
}

// Both only move grains: diffusion within the rolling layer, erosion from the static phase into it.
TEST(PdeTerms, DiffusionAndErosionConserveMassForAnyState) {
  const Problem p = extras_problem(Scheme::upwind, Grid::geometric);
  const std::vector<double> y = state(p, 4);
  for (Rhs f : {f_diffusion, f_erosion}) {
    std::vector<double> out(y.size(), 0.0);
    f(p, y.data(), out.data());
    double sum = 0, magnitude = 0;
    for (int i = 0; i < p.N; ++i)
      for (int k = 0; k < p.m; ++k) {
        const double term = out[static_cast<std::size_t>(i * p.m + k)] * p.dx[static_cast<std::size_t>(i)];
        sum += term;
        magnitude += std::abs(term);
      }
    EXPECT_GT(magnitude, 0.1);  // the state exercises the term
    EXPECT_NEAR(sum, 0.0, 1e-14);
  }
}

TEST(PdeTerms, ErosionBelowThresholdDoesNothing) {
  const Problem p = extras_problem(Scheme::upwind, Grid::uniform);
  std::vector<double> y(static_cast<std::size_t>(p.size()), 0.0);
  for (int i = 0; i < p.N; ++i)
    y[static_cast<std::size_t>(p.h_index(i))] = 0.849 * p.xc[static_cast<std::size_t>(i)];
  std::vector<double> out(y.size(), 0.0);
  f_erosion(p, y.data(), out.data());  // slope 1e-3 below theta_max: exactly nothing
  for (double v : out) EXPECT_EQ(v, 0.0);
}

// The collision matrix (thick and thin, with spontaneous erosion): its Jacobian, the band, and the
// balance of its rows. Angles per pair spread around the test state's cell angles so that capture,
// amplification and the rounded kinks all occur; phi spans (0, 1) and one cell each sits outside it
// (the clamp); the buried composition differs from phi.
Problem matrix_problem(bool thick, Scheme scheme) {
  TheoryParams t;
  t.L = 20.0;
  t.gamma = 0.7;
  t.mixture = MixtureParams{0.1, 0.2, 0.95, 0.8, std::nullopt};
  PdeParams d;
  d.N = 12;
  d.scheme = scheme;
  d.closure = Closure::matrix;
  d.matrix.thick = thick;
  d.matrix.theta[0][1] = 0.85;
  d.matrix.theta[1][0] = 0.9;
  d.matrix.gamma[1][1] = 0.4;
  d.matrix.active_layer = 0.3;
  d.R_c = 0.05;
  d.theta_max = 0.87;
  d.kink_width = 0.1;
  Problem p = make_problem(t, d);
  for (int i = 0; i < p.N; ++i) p.buried_phi[static_cast<std::size_t>(i)] = 0.1 + 0.05 * i;
  return p;
}

std::vector<double> matrix_state(const Problem& p, unsigned seed) {
  std::vector<double> y = state(p, seed);
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  for (int i = 0; i < p.N; ++i) {
    y[static_cast<std::size_t>(p.phi_index(i))] = i == 3 ? -0.1 : i == 5 ? 1.1 : u(rng);
    y[static_cast<std::size_t>(p.S_index(i))] = 10 * u(rng);
  }
  return y;
}

TEST(PdeTerms, MatrixJacobianMatchesDifferences) {
  for (bool thick : {true, false})
    for (Scheme s : {Scheme::upwind, Scheme::muscl}) {
      const Problem p = matrix_problem(thick, s);
      for (unsigned seed : {2u, 8u, 13u})
        expect_jacobian_matches(
            p, matrix_state(p, seed), f_matrix_exchange, J_matrix_exchange,
            std::string("matrix ") + (thick ? "thick " : "thin ") + std::string(to_string(s)));
    }
}

// What the exchange takes from the rolling layer it adds to the pile (h rows), and what the active layer
// gains in up grains plus what it passes down (S) is the up deposit: for any state.
TEST(PdeTerms, MatrixRowsBalance) {
  const Problem p = matrix_problem(true, Scheme::upwind);
  const std::vector<double> y = matrix_state(p, 21);
  std::vector<double> f(y.size(), 0.0);
  f_matrix_exchange(p, y.data(), f.data());
  std::vector<double> g(static_cast<std::size_t>(2 * p.N));
  matrix_exchange_rates(p, y.data(), g.data());
  for (int i = 0; i < p.N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double Rsum =
        f[static_cast<std::size_t>(p.R_index(i, 0))] + f[static_cast<std::size_t>(p.R_index(i, 1))];
    EXPECT_NEAR(f[static_cast<std::size_t>(p.h_index(i))] + p.Q / p.L, -Rsum, 1e-14);
    EXPECT_NEAR(f[static_cast<std::size_t>(p.R_index(i, 0))], -g[2 * k], 1e-14);
    EXPECT_NEAR(p.active_layer * f[static_cast<std::size_t>(p.phi_index(i))] +
                    f[static_cast<std::size_t>(p.S_index(i))],
                g[2 * k], 1e-14);
  }
}

TEST(PdeTerms, GeometricGridSpansTheSiloWithTheRequestedWallCell) {
  const std::vector<double> xf = geometric_faces(200.0, 400, 1e-3);
  EXPECT_EQ(xf.front(), 0.0);
  EXPECT_EQ(xf.back(), 200.0);
  EXPECT_NEAR(xf[1], 1e-3, 1e-15);
  for (std::size_t i = 1; i < xf.size(); ++i) EXPECT_GT(xf[i], xf[i - 1]);
  EXPECT_THROW(geometric_faces(1.0, 10, 0.2), std::invalid_argument);
}

}  // namespace
}  // namespace silofill::continuum::pde
