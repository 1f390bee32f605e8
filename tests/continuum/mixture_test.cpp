// Eqs. 4-7: identities, the defining ODE, species balance, and overflow safety at the edges.
#include "silofill/continuum/mixture.hpp"

#include <gsl/gsl_integration.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace silofill::continuum {
namespace {

struct Case {
  double Q_up, Q_dn, r;
};
const Case kCases[] = {
    {0.15, 0.15, 0.19}, {0.15, 0.15, 0.51}, {0.05, 0.25, 0.3}, {0.25, 0.05, 1.7}, {0.1, 0.2, 50.0}};
constexpr double L = 200.0;

TEST(Mixture, FractionsSumToOneAndPhiSumsToOne) {
  for (const Case& c : kCases)
    for (double x : {1e-300, 1e-10, 0.5, 1.0, 37.0, 199.0, 200.0}) {
      const MixtureFractions m = mixture_fractions(x, L, c.Q_up, c.Q_dn, c.r);
      EXPECT_NEAR(m.f_up + m.f_dn, 1.0, 2e-16) << x;
      EXPECT_NEAR(m.phi_up + m.phi_dn, 1.0, 4e-15 * (1 + c.r)) << x;
      EXPECT_TRUE(std::isfinite(m.f_up) && std::isfinite(m.f_dn) && std::isfinite(m.phi_up) &&
                  std::isfinite(m.phi_dn));
    }
}

TEST(Mixture, TopFractionIsFeedComposition) {
  for (const Case& c : kCases)
    EXPECT_NEAR(mixture_fractions(L, L, c.Q_up, c.Q_dn, c.r).f_up, c.Q_up / (c.Q_up + c.Q_dn), 1e-15);
}

TEST(Mixture, MatchesTextbookFormWhereThatIsFinite) {
  for (const Case& c : kCases)
    for (double x : {0.5, 3.0, 50.0, 150.0}) {
      const double textbook_up = 1.0 / (1.0 + (c.Q_dn / c.Q_up) * std::pow(L / x, c.r));
      const double textbook_dn = 1.0 / (1.0 + (c.Q_up / c.Q_dn) * std::pow(x / L, c.r));
      if (!(textbook_up > 1e-300)) continue;
      const MixtureFractions m = mixture_fractions(x, L, c.Q_up, c.Q_dn, c.r);
      EXPECT_NEAR(m.f_up / textbook_up, 1.0, 1e-12) << "x=" << x << " r=" << c.r;
      EXPECT_NEAR(m.f_dn / textbook_dn, 1.0, 1e-12);
    }
}

// x f' = r f (1 - f), checked with a centred difference in ln x.
TEST(Mixture, SatisfiesLogisticOde) {
  for (const Case& c : kCases) {
    if (c.r > 5) continue;
    for (double x : {0.7, 5.0, 80.0, 190.0}) {
      const double h = 1e-5;
      const double fp = mixture_fractions(x * std::exp(h), L, c.Q_up, c.Q_dn, c.r).f_up;
      const double fm = mixture_fractions(x * std::exp(-h), L, c.Q_up, c.Q_dn, c.r).f_up;
      const MixtureFractions m = mixture_fractions(x, L, c.Q_up, c.Q_dn, c.r);
      EXPECT_NEAR((fp - fm) / (2 * h), c.r * m.f_up * m.f_dn, 1e-8);
    }
  }
}

// Deposition is uniform (Q/L per unit length), so the up grains deposited over the silo must equal Q_up.
TEST(Mixture, SpeciesBalance) {
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(1000);
  for (const Case& c : kCases) {
    if (c.r > 5) continue;
    struct Data {
      const Case* c;
    } data{&c};
    gsl_function F{[](double x, void* p) {
                     const Case& cc = *static_cast<Data*>(p)->c;
                     return mixture_fractions(x, L, cc.Q_up, cc.Q_dn, cc.r).phi_up;
                   },
                   &data};
    double integral = 0, err = 0;
    ASSERT_EQ(gsl_integration_qags(&F, 0.0, L, 0.0, 1e-12, 1000, w, &integral, &err), 0);
    const double Q = c.Q_up + c.Q_dn;
    EXPECT_NEAR(integral * Q / L, c.Q_up, 1e-10) << "r=" << c.r;
  }
  gsl_integration_workspace_free(w);
}

TEST(Mixture, PowerLawEdgeKeepsRelativePrecision) {
  // f_up ~ (Q_up/Q_dn) (x/L)^r for x -> 0: no underflow to 0 while the true value is representable.
  const MixtureFractions m = mixture_fractions(1e-300, L, 0.15, 0.15, 0.5);
  const double expected = std::exp(0.5 * std::log(1e-300 / L));
  EXPECT_NEAR(m.f_up / expected, 1.0, 1e-12);
  const MixtureFractions big = mixture_fractions(1e-3, L, 0.1, 0.2, 50.0);
  EXPECT_GE(big.f_up, 0.0);
  EXPECT_TRUE(std::isfinite(big.phi_dn));
  EXPECT_NEAR(big.f_dn, 1.0, 1e-15);
}

TEST(Mixture, ErosionFlagWhereRfExceedsOne) {
  const MixtureFractions m = mixture_fractions(L, L, 0.25, 0.05, 1.7);  // r f = 1.7 * 5/6 > 1
  EXPECT_TRUE(m.erodes_dn);
  EXPECT_LT(m.phi_dn, 0.0);
  EXPECT_FALSE(mixture_fractions(L, L, 0.15, 0.15, 0.51).erodes_dn);
}

TEST(Mixture, ClosureAExponentAndAngle) {
  EXPECT_DOUBLE_EQ(closure_a_exponent(2.0, 0.5, 200.0, 0.3), 2.0 * 0.5 * 200.0 / 0.3);
  EXPECT_DOUBLE_EQ(closure_a_theta(1.0, 1.0, 0.5, 0.3, 1.0, 200.0), 1.0 - 0.3 / 200.0);
  EXPECT_DOUBLE_EQ(closure_a_theta(0.0, 1.0, 0.5, 0.3, 1.0, 200.0), 0.5 - 0.3 / 200.0);
}

}  // namespace
}  // namespace silofill::continuum
