// rho + c ln rho = eta against the 50-digit reference over |c| in [1e-12, 1e3], eta in [1e-300, 1].
#include "silofill/continuum/log_equation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "silofill/continuum/rt_reference.hpp"

namespace silofill::continuum {
namespace {

constexpr double kTolerance = 1e-13;

std::vector<double> logspace(double lo_exp, double hi_exp, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(std::pow(10.0, lo_exp + (hi_exp - lo_exp) * i / (n - 1)));
  return v;
}

// Checks one point against the reference; returns the relative error (0 for agreeing no_solution).
double check_point(double c, double eta) {
  const Root got = solve_log_equation(c, eta);
  const Root ref = solve_log_equation_reference(c, eta);
  EXPECT_EQ(got.status, ref.status) << "c=" << c << " eta=" << eta;
  if (got.status != RootStatus::ok || ref.status != RootStatus::ok) {
    EXPECT_TRUE(std::isnan(got.value)) << "a no_solution must not carry a number";
    return 0.0;
  }
  EXPECT_TRUE(std::isfinite(got.value) && got.value > 0.0) << "c=" << c << " eta=" << eta;
  const double err = std::abs(got.value - ref.value) / ref.value;
  EXPECT_LE(err, kTolerance) << "c=" << c << " eta=" << eta << " got " << got.value << " ref " << ref.value;
  return err;
}

TEST(LogEquation, MatchesReferenceOnLogGrid) {
  double worst = 0.0;
  int solved = 0, unsolved = 0;
  for (double kappa : logspace(-12, 3, 61)) {
    for (double eta : logspace(-300, 0, 101)) {
      for (double c : {kappa, -kappa}) {
        worst = std::max(worst, check_point(c, eta));
        (solve_log_equation(c, eta).status == RootStatus::ok ? solved : unsolved)++;
      }
    }
  }
  EXPECT_GT(solved, 7000);
  EXPECT_GT(unsolved, 100);  // the grid does cross below turning points
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(LogEquation, MatchesReferenceOnLinearEta) {
  for (double kappa : logspace(-12, 3, 46))
    for (int i = 1; i <= 100; ++i)
      for (double c : {kappa, -kappa}) check_point(c, i / 100.0);
}

TEST(LogEquation, MatchesReferenceAtRandomPoints) {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> log_kappa(-12.0, 3.0), log_eta(-300.0, 0.0), unit(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const double kappa = std::pow(10.0, log_kappa(rng));
    const double eta = i % 2 ? std::pow(10.0, log_eta(rng)) : unit(rng);
    if (!(eta > 0.0)) continue;
    check_point(i % 4 < 2 ? kappa : -kappa, eta);
  }
}

// Approaching the turning point eta* = k (1 - ln k) from above, where the double difference cancels.
TEST(LogEquation, MatchesReferenceNearTurningPoint) {
  int checked = 0;
  for (double k : logspace(-12, std::log10(std::exp(1.0)), 40)) {
    const double eta_star = log_equation_turning_point(-k);
    if (!(eta_star > 0.0 && eta_star <= 1.0)) continue;
    for (int m = 1; m <= 16; ++m) {
      check_point(-k, eta_star * (1.0 + std::pow(10.0, -m)));
      check_point(-k, eta_star * (1.0 - std::pow(10.0, -m)));
    }
    double eta = eta_star;
    for (int ulp = 0; ulp < 8; ++ulp) {
      check_point(-k, eta);
      check_point(-k, std::nextafter(eta_star, 0.0) - ulp * eta_star * 1e-16);
      eta = std::nextafter(eta, 2.0);
    }
    ++checked;
  }
  EXPECT_GT(checked, 30);
}

TEST(LogEquation, NoSpuriousRootBelowTurningPoint) {
  for (double k : {1e-12, 1e-6, 1e-3, 0.1, 0.5, 1.0, 2.0}) {
    const double eta_star = log_equation_turning_point(-k);
    ASSERT_GT(eta_star, 0.0);
    for (double f : {0.999999, 0.9, 0.5, 1e-3, 1e-100}) {
      const Root r = solve_log_equation(-k, eta_star * f);
      EXPECT_EQ(r.status, RootStatus::no_solution) << "k=" << k << " f=" << f;
      EXPECT_TRUE(std::isnan(r.value));
    }
  }
}

TEST(LogEquation, ResidualIsRoundoffAndOnPhysicalBranch) {
  for (double kappa : logspace(-12, 3, 31)) {
    for (double eta : logspace(-12, 0, 25)) {
      for (double c : {kappa, -kappa}) {
        const Root r = solve_log_equation(c, eta);
        if (r.status != RootStatus::ok) continue;
        const double rho = r.value;
        const double residual = rho + c * std::log(rho) - eta;
        // one ulp of rho moves the left side by |rho + c| ulp: the residual's own condition number
        const double scale = std::abs(rho) + std::abs(c) + std::abs(c * std::log(rho)) + eta;
        EXPECT_LE(std::abs(residual), 8 * std::numeric_limits<double>::epsilon() * scale)
            << "c=" << c << " eta=" << eta;
        if (c < 0) {
          EXPECT_GE(rho, -c * (1 - 1e-15)) << "root off the physical branch rho >= k";
        }
      }
    }
  }
}

TEST(LogEquation, BothFormsReachOneAtThePouringWall) {
  for (double kappa : {1e-12, 1e-6, 1e-3, 0.1, 0.5, 0.99}) {
    EXPECT_NEAR(solve_log_equation(kappa, 1.0).value, 1.0, 1e-15);
    EXPECT_NEAR(solve_log_equation(-kappa, 1.0).value, 1.0, 1e-15);
  }
}

TEST(LogEquation, ContinuousWithLinearProfileAsKappaVanishes) {
  for (double eta : {1e-6, 1e-3, 0.1, 0.5, 1.0}) {
    double previous = std::numeric_limits<double>::infinity();
    for (double kappa : logspace(-3, -12, 10)) {
      for (double c : {kappa, -kappa}) {
        const Root r = solve_log_equation(c, eta);
        if (r.status != RootStatus::ok) continue;
        // rho - eta = -c ln rho exactly, so the departure from linear is first order in kappa
        EXPECT_NEAR(r.value, eta, 1.01 * kappa * std::abs(std::log(r.value)) + 1e-15);
      }
      const double dev = std::abs(solve_log_equation(kappa, eta).value - eta);
      EXPECT_LE(dev, previous + 2 * std::numeric_limits<double>::epsilon() * eta);
      previous = dev;
    }
  }
}

// physics.md hard case 7: the naive Lambert-W forms give inf here.
TEST(LogEquation, HardCaseSeven) {
  EXPECT_NEAR(solve_log_equation(1e-3, 0.8).value, 0.800222865, 1e-9);
  EXPECT_NEAR(solve_log_equation(-1e-3, 0.8).value, 0.799776577, 1e-9);
}

TEST(LogEquation, NonFiniteAndNonPositiveInputsAreNoSolution) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (auto [c, eta] :
       std::vector<std::pair<double, double>>{{nan, 0.5}, {0.1, nan}, {inf, 0.5}, {0.1, 0.0}, {0.1, -1.0}})
    EXPECT_EQ(solve_log_equation(c, eta).status, RootStatus::no_solution);
  EXPECT_EQ(solve_log_equation(0.0, 0.25).value, 0.25);
}

TEST(LogEquation, ExtremeCoefficientsStayFinite) {
  for (double c : {1e-300, 1e-200, 1e100, 1e300})
    for (double eta : {1e-300, 1e-10, 1.0}) {
      const Root r = solve_log_equation(c, eta);
      ASSERT_EQ(r.status, RootStatus::ok);
      EXPECT_TRUE(std::isfinite(r.value) && r.value > 0.0) << c << " " << eta;
      check_point(c, eta);
    }
}

}  // namespace
}  // namespace silofill::continuum
