// The consistency table's rows (compare/consistency.hpp): the pull and its verdict.
#include "silofill/compare/consistency.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace silofill::compare {
namespace {

TEST(Consistency, PullIsTheDifferenceOverTheCombinedError) {
  const ConsistencyRow r = consistency_row("rel", "a", {1.0, 0.3}, "b", {0.5, 0.4});
  EXPECT_DOUBLE_EQ(r.pull, 0.5 / 0.5);
  EXPECT_EQ(r.verdict, "holds");
  EXPECT_EQ(consistency_row("rel", "a", {2.25, 0.3}, "b", {1.0, 0.4}).verdict, "tension");
  EXPECT_EQ(consistency_row("rel", "a", {-1.0, 0.3}, "b", {1.0, 0.4}).verdict, "fails");
}

TEST(Consistency, AMissingSideIsNoEstimate) {
  const double nan = std::nan("");
  EXPECT_EQ(consistency_row("rel", "a", {nan, nan}, "b", {1.0, 0.1}).verdict, "no estimate");
  EXPECT_TRUE(std::isnan(consistency_row("rel", "a", {1.0, 0.0}, "b", {1.0, 0.0}).pull));
  // One exact side: the pull is against the other side's error alone.
  EXPECT_DOUBLE_EQ(consistency_row("rel", "a", {1.3, 0.1}, "b", {1.0, 0.0}).pull, 3.0);
}

TEST(Consistency, MarkdownHasOneRowPerRelation) {
  const std::string md = consistency_markdown({consistency_row("first relation", "a", {1, 0.1}, "b", {1, 0.1}),
                                               consistency_row("second", "a", {1, 0.1}, "b", {2, 0.1})});
  EXPECT_NE(md.find("| first relation | a | 1 ± 0.1 | b | 1 ± 0.1 | +0.00 | holds |"), std::string::npos) << md;
  EXPECT_NE(md.find("| second |"), std::string::npos);
  EXPECT_NE(md.find("fails"), std::string::npos);
}

}  // namespace
}  // namespace silofill::compare
