// Pseudo-transient continuation (pseudo_transient.hpp): its end point is the transient's steady state, and
// it says when it stops short.
#include "silofill/continuum/pde/pseudo_transient.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "silofill/continuum/pde/run.hpp"

namespace silofill::continuum::pde {
namespace {

TheoryParams mono_silo() {
  TheoryParams t;  // L = 200, v0 = 0.9, gamma = 1, theta_rep = 57 deg
  t.Q = 0.3;
  return t;
}

// From an empty silo, the same rolling layer as the time integration (the height is left free: only slopes
// enter the steady equations, so it is compared up to a constant).
TEST(PseudoTransient, EndsAtTheTransientsSteadyState) {
  PdeParams d;
  d.N = 50;
  d.steady_tol = 1e-10;
  const RunResult transient = run(mono_silo(), d);
  ASSERT_TRUE(transient.steady);
  const Problem& p = transient.problem;
  std::vector<double> y = empty_silo(p);
  const PseudoTransientOutcome pt = pseudo_transient(System{&p, {}}, y, 1e-10, 5000);
  ASSERT_TRUE(pt.reached) << pt.failure;
  EXPECT_TRUE(pt.failure.empty());
  EXPECT_LE(pt.residual, 1e-10);
  const auto h0 = static_cast<std::size_t>(p.h_index(0));
  double dR = 0, dh = 0;
  for (int i = 0; i < p.N; ++i) {
    const auto h = static_cast<std::size_t>(p.h_index(i)), R = static_cast<std::size_t>(p.R_index(i, 0));
    dR = std::max(dR, std::abs(y[R] - transient.y[R]) / (p.Q / p.v0));
    dh = std::max(dh, std::abs((y[h] - y[h0]) - (transient.y[h] - transient.y[h0])) / p.L);
  }
  std::printf("pseudo-transient vs transient (N = 50): %ld steps, max dR = %.3g Q/v0, max dh = %.3g L\n",
              pt.steps, dR, dh);
  // Both stop at a residual of 1e-10 Q/L; measured 9e-12 (R) and 4e-14 (h).
  EXPECT_LT(dR, 1e-9);
  EXPECT_LT(dh, 1e-9);
}

TEST(PseudoTransient, StopsAtItsStepBudgetAndSaysSo) {
  PdeParams d;
  d.N = 50;
  const Problem p = make_problem(mono_silo(), d);
  std::vector<double> y = empty_silo(p);
  const PseudoTransientOutcome pt = pseudo_transient(System{&p, {}}, y, 1e-10, 3);
  EXPECT_FALSE(pt.reached);
  EXPECT_EQ(pt.steps, 3);
  EXPECT_EQ(pt.failure, "no steady state within 3 steps");
  EXPECT_GT(pt.residual, 1e-10);
  EXPECT_TRUE(std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); }));
}

}  // namespace
}  // namespace silofill::continuum::pde
