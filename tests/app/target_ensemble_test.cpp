// The rules of a targeted run (study/src/target_ensemble.hpp): parsing --target, and the next round's size.
#include "target_ensemble.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace silofill::study {
namespace {

const std::vector<std::string> kKnown{"r", "theta_rep_deg", "v0"};

TEST(Target, ParsesNameErrEqualsValue) {
  std::string error;
  const auto t = parse_target("theta_rep_deg_err=0.25", kKnown, error);
  ASSERT_TRUE(t) << error;
  EXPECT_EQ(t->quantity, "theta_rep_deg");
  EXPECT_EQ(t->value, 0.25);
  for (const char* bad : {"r", "r_err", "r_err=", "r_err=0", "r_err=-0.1", "r_err=1e", "r_err=nan", "x_err=1",
                          "_err=1", "r_er=0.1", "r_err=0.1x"}) {
    error.clear();
    EXPECT_FALSE(parse_target(bad, kKnown, error)) << bad;
    EXPECT_NE(error.find("--target"), std::string::npos) << bad;
  }
  error.clear();
  parse_target("x_err=1", kKnown, error);
  EXPECT_NE(error.find("r_err, theta_rep_deg_err, v0_err"), std::string::npos) << error;
}

// n (se/target)^2 from the 1/sqrt(n) law, at most 2 n, at least n + 1, never beyond the limit; an
// undefined error doubles.
TEST(Target, NextRoundFollowsTheInverseSquareRootLaw) {
  EXPECT_EQ(next_member_count(16, 0.012, 0.010, 1000), 24);  // 16 * 1.44 = 23.04 -> 24
  EXPECT_EQ(next_member_count(8, 0.05, 0.010, 1000), 16);    // 200, capped at 2 n
  EXPECT_EQ(next_member_count(20, 0.01001, 0.010, 1000), 21);
  EXPECT_EQ(next_member_count(8, std::nan(""), 0.01, 1000), 16);
  EXPECT_EQ(next_member_count(600, 0.02, 0.01, 1000), 1000);
  EXPECT_EQ(next_member_count(1000, 0.02, 0.01, 1000), 1000);
}

}  // namespace
}  // namespace silofill::study
