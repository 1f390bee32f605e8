// Rules between parameters (continuum::check_theory_params, as reported by the loader), and inputs
// that must produce diagnostics rather than crashes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "silofill/continuum/theory_params.hpp"
#include "silofill/scene/scene.hpp"

namespace {

using silofill::continuum::ParamProblem;
using silofill::continuum::TheoryParams;
using silofill::scene::Diagnostic;
using silofill::scene::load_scene_text;
using silofill::scene::LoadResult;

std::string dump(const LoadResult& r) {
  std::string out;
  for (const auto& d : r.problems) out += d.format() + "\n";
  return out.empty() ? "(no problems)\n" : out;
}

LoadResult load(std::string_view text) { return load_scene_text(text, "t.toml"); }

std::vector<std::string> keys_of(const std::vector<ParamProblem>& problems) {
  std::vector<std::string> keys;
  for (const auto& p : problems) keys.push_back(p.key);
  return keys;
}

constexpr std::string_view kSilo = "[silo]\nL = 200.0\nQ = 0.3\n";

TEST(scene_rules, FileBreakingThreeRules) {
  auto r = silofill::scene::load_scene_file(std::filesystem::path(SILOFILL_SOURCE_DIR) /
                                            "tests/app/data/cross_rules.toml");
  ASSERT_EQ(r.problems.size(), 3u) << dump(r);
  EXPECT_EQ(r.problems[0].key, "theory.theta_n");  // absent: at the [theory] header
  EXPECT_EQ(r.problems[0].line, 9);
  EXPECT_EQ(r.problems[0].column, 1);
  EXPECT_EQ(r.problems[1].key, "theory.lambda");
  EXPECT_EQ(r.problems[1].line, 12);
  EXPECT_EQ(r.problems[2].key, "theory.x_min");
  EXPECT_EQ(r.problems[2].line, 13);
  EXPECT_EQ(r.problems[2].message, "x_min = 250 is not less than L = 200");
}

TEST(scene_rules, ThickFlowWithThetaNLoads) {
  auto r = load(std::string(kSilo) + "[theory]\nflow = \"thick\"\ntheta_n_deg = 50\n");
  ASSERT_TRUE(r.scene) << dump(r);
  EXPECT_NEAR(r.scene->theory.theta_n, 50 * std::numbers::pi / 180, 1e-15);
}

TEST(scene_rules, MissingThetaNOfAnOverriddenFlowIsReportedAtTheOverride) {
  // The file has no [theory] header to point at: the override that created the table is the place.
  auto r = load_scene_text(kSilo, "t.toml", {"theory.flow=thick"});
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].key, "theory.theta_n");
  EXPECT_EQ(r.problems[0].file, "--set");  // the override created [theory]
  EXPECT_EQ(r.problems[0].line, 1);
}

TEST(scene_rules, StickierSpeciesMustHaveTheLargerAngle) {
  auto r =
      load("[silo]\nL = 200\n[mixture]\nQ_up = 0.15\nQ_dn = 0.15\ntheta_up_deg = 30\ntheta_dn_deg = 40\n");
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].key, "mixture.theta_up_deg");  // as written
  EXPECT_EQ(r.problems[0].line, 6);
  EXPECT_EQ(r.problems[0].expected, "theta_up > theta_dn: 'up' is the stickier species");
}

TEST(scene_rules, MixtureTotalFeedMustMatchQ) {
  const std::string mixture = "[mixture]\nQ_up = 0.1\nQ_dn = 0.2\ntheta_up = 1\ntheta_dn = 0.5\n";
  EXPECT_TRUE(load("[silo]\nL = 200\nQ = 0.3\n" + mixture).scene);  // 0.1 + 0.2 != 0.3 by one ulp only
  auto r = load("[silo]\nL = 200\nQ = 0.31\n" + mixture);
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].key, "silo.Q");
  EXPECT_EQ(r.problems[0].line, 3);
  EXPECT_EQ(r.problems[0].message, "Q = 0.31 differs from Q_up + Q_dn = 0.30000000000000004");
}

TEST(scene_rules, TangentSlopeNeedsTheAngleAtXMinAboveMinusHalfPi) {
  // theta_rep = 57 deg, v0 = 0.9, gamma = 1: x_min must exceed 0.9 / (0.9948... + pi/2) = 0.3508...
  EXPECT_TRUE(load(std::string(kSilo) + "[theory]\nslope = \"tan\"\nx_min = 0.36\n").scene);
  auto r = load(std::string(kSilo) + "[theory]\nslope = \"tan\"\nx_min = 0.3\n");
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].key, "theory.x_min");
  EXPECT_EQ(r.problems[0].line, 6);
  EXPECT_EQ(r.problems[0].expected, "x_min > v0/(gamma (theta_rep + pi/2)) = 0.35079048681478975");
  // Linear slopes have no such limit, and neither has thick flow.
  EXPECT_TRUE(load(std::string(kSilo) + "[theory]\nx_min = 0.3\n").scene);
}

TEST(scene_rules, ConservativeFormShiftsTheTangentLimitByLambda) {
  TheoryParams p;
  p.theta_rep = 0.99483767363676778;
  p.slope = silofill::continuum::SlopeModel::tangent;
  p.rt_form = silofill::continuum::RtForm::conservative;
  p.lambda = 0.1;
  p.x_min = 0.3;  // too close without lambda, fine with it: 0.9 / (0.3 + 0.1) = 2.25 < 0.995 + pi/2
  EXPECT_TRUE(check_theory_params(p).empty());
  p.lambda = -0.1;
  auto problems = check_theory_params(p);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].key, "theory.x_min");
  EXPECT_EQ(problems[0].expected, "x_min > (v0/(theta_rep + pi/2) - lambda)/gamma = 0.4507904868147897");
}

TEST(scene_rules, CheckTheoryParamsDirectly) {
  TheoryParams p;  // the struct defaults are a valid thin-flow parameter set
  EXPECT_TRUE(check_theory_params(p).empty());
  p.flow = silofill::continuum::FlowModel::thick;
  p.theta_n = std::nan("");
  p.lambda = 0.5;
  p.x_min = 200;
  EXPECT_EQ(keys_of(check_theory_params(p)),
            (std::vector<std::string>{"theory.theta_n", "theory.lambda", "theory.x_min"}));
}

TEST(scene_rules, RuleSkippedWhenAnInputFailedItsOwnCheck) {
  // L = -5 is rejected; comparing x_min with the default L = 200 in its place would judge a value the
  // user never wrote, so only the L problem is reported.
  auto r = load("[silo]\nL = -5\nQ = 0.3\n[theory]\nx_min = 250\n");
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].key, "silo.L");
}

TEST(scene_rules, ModelNamesRoundTrip) {
  using namespace silofill::continuum;
  for (auto f : {RtForm::paper, RtForm::minus, RtForm::conservative})
    EXPECT_EQ(rt_form_from_string(to_string(f)), f);
  for (auto f : {FlowModel::thin, FlowModel::thick}) EXPECT_EQ(flow_model_from_string(to_string(f)), f);
  EXPECT_EQ(to_string(SlopeModel::tangent), "tan");
  EXPECT_EQ(slope_model_from_string("tan"), SlopeModel::tangent);
  EXPECT_EQ(slope_model_from_string("tangent"), std::nullopt);
  EXPECT_EQ(rt_form_from_string("Paper"), std::nullopt);
}

// Inputs that broke parsers before: each must come back as diagnostics, never as a crash or a throw.
TEST(scene_rules, EmptyFile) {
  auto r = load("");
  ASSERT_EQ(r.problems.size(), 2u) << dump(r);
  EXPECT_EQ(r.problems[0].key, "silo.L");
  EXPECT_EQ(r.problems[1].key, "silo.Q");
}

TEST(scene_rules, BinaryGarbage) {
  std::string garbage;
  unsigned x = 12345;
  for (int i = 0; i < 4096; ++i) {
    x = x * 1103515245u + 12345u;
    garbage += static_cast<char>(x >> 24);
  }
  garbage[100] = '\0';
  auto r = load(garbage);
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].message.rfind("syntax error", 0), 0u);
}

TEST(scene_rules, HugeNumbers) {
  auto r = load("[silo]\nL = 1e308\nQ = 99999999999999999999\n");
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);  // the integer overflows 64 bits: a syntax error
  EXPECT_EQ(r.problems[0].line, 3);
  auto big = load("[silo]\nL = 1.7e308\nQ = 0.3\n[theory]\npoints = 9223372036854775807\nx_min = 5e-324\n");
  ASSERT_EQ(big.problems.size(), 1u) << dump(big);
  EXPECT_EQ(big.problems[0].message, "9223372036854775807 is out of range");
}

TEST(scene_rules, DeeplyNestedTables) {
  std::string header = "[a";
  for (int i = 0; i < 100000; ++i) header += ".a";
  auto r = load(header + "]\n");
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].line, 1);
  EXPECT_NE(r.problems[0].message.find("nested more than"), std::string::npos);

  std::string dotted = std::string(kSilo) + "[theory]\nv0";
  for (int i = 0; i < 100000; ++i) dotted += ".x";
  auto d = load(dotted + " = 1\n");
  ASSERT_EQ(d.problems.size(), 1u) << dump(d);
  EXPECT_EQ(d.problems[0].line, 5);

  std::string inline_tables = "x = ";
  for (int i = 0; i < 5000; ++i) inline_tables += "{a = ";
  EXPECT_EQ(load(inline_tables + "1" + std::string(5000, '}')).problems.size(), 1u);
  EXPECT_EQ(load("x = " + std::string(100000, '[') + std::string(100000, ']')).problems.size(), 1u);
}

TEST(scene_rules, ModestNestingAndDotsInStringsAreNotNesting) {
  // Dots inside strings, comments and numbers do not count; only real nesting could exhaust the stack.
  std::string many_dots = std::string(kSilo) + "[scene]\ndescription = \"" + std::string(10000, '.') +
                          "\" # " + std::string(10000, '.') + "\n";
  EXPECT_TRUE(load(many_dots).scene) << dump(load(many_dots));
  std::string header = "[silo";
  for (int i = 0; i < 200; ++i) header += ".x";
  auto r = load(header + "]\n");
  ASSERT_FALSE(r.problems.empty());
  for (const auto& p : r.problems) EXPECT_EQ(p.message.find("nested"), std::string::npos) << p.format();
}

}  // namespace
