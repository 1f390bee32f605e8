// The exchange-law angle of an ensemble as `lattice` and `calibrate` report it
// (study/src/pile_exchange_law.hpp): member errors when there are usable ones, the scatter otherwise, and no
// angle for a pile the law does not describe.
#include "pile_exchange_law.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace silofill::study {
namespace {

constexpr double kThetaRep = 0.9, kK = 0.002;  // radians; L = 100, Q = 0.3: u = 0.003, gamma = 1.5

lattice::EnsembleProfiles profiles(int members, double K) {
  lattice::EnsembleProfiles e;
  for (int b = 0; b < 100; ++b) {
    const double x = b + 0.5, R = 0.005 * (x + 5.0);
    e.x.push_back(x);
    e.R.push_back(R);
    e.R_err.push_back(0.001);
    e.theta.push_back(kThetaRep - K / R + (b % 2 ? 1e-3 : -1e-3));  // a scatter for the errors
    e.theta_err.push_back(1e-3);
  }
  e.members.resize(static_cast<std::size_t>(members));
  return e;
}

lattice::LatticeParams params() {
  lattice::LatticeParams p;
  p.columns = 100;
  p.Q = 0.3;
  p.slope_window = 5;
  return p;
}

TEST(PileExchangeLaw, UsesTheMembersErrorsWhenEveryColumnHasOne) {
  const PileExchangeLaw law = pile_exchange_law(profiles(2, kK), params());
  ASSERT_TRUE(law.fit) << law.why_not;
  EXPECT_FALSE(law.errors_from_scatter);
  EXPECT_NEAR(law.fit->theta_rep.value, kThetaRep, 5.0 * law.fit->theta_rep.error);
  EXPECT_NEAR(law.fit->gamma.value, 0.003 / law.fit->K.value, 1e-12);
}

TEST(PileExchangeLaw, FallsBackToTheScatterForOneMemberOrAZeroError) {
  lattice::EnsembleProfiles zero = profiles(2, kK);
  zero.theta_err[50] = 0.0;  // two members with the same windowed slope at x = 50.5
  for (const lattice::EnsembleProfiles& e : {profiles(1, kK), zero}) {
    const PileExchangeLaw law = pile_exchange_law(e, params());
    ASSERT_TRUE(law.fit) << law.why_not;
    EXPECT_TRUE(law.errors_from_scatter);
    EXPECT_GT(law.fit->theta_rep.error, 0.0);
    EXPECT_NEAR(law.fit->theta_rep.value, kThetaRep, 5.0 * law.fit->theta_rep.error);
    EXPECT_EQ(exchange_law_json(law).at("chi2_per_dof").dump(), "null");  // NaN, written as null
  }
}

TEST(PileExchangeLaw, GivesNoAngleForAPileTheLawDoesNotDescribe) {
  const PileExchangeLaw law = pile_exchange_law(profiles(2, -kK), params());  // steeper where R is small
  EXPECT_FALSE(law.fit);
  EXPECT_NE(law.why_not.find("the law does not describe this pile: K = "), std::string::npos) << law.why_not;
  EXPECT_FALSE(exchange_law_json(law).at("fitted").get<bool>());
}

// No member steady: the profile is NaN; the reason is that, not the fit's complaint about an array entry.
TEST(PileExchangeLaw, SaysSoWhenNoMemberReachedTheSteadyState) {
  lattice::EnsembleProfiles e = profiles(2, kK);
  e.theta[30] = std::nan("");
  const PileExchangeLaw law = pile_exchange_law(e, params());
  EXPECT_FALSE(law.fit);
  EXPECT_NE(law.why_not.find("no steady profile at x = 30.5"), std::string::npos) << law.why_not;
}

}  // namespace
}  // namespace silofill::study
