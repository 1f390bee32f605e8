// `--set table.key=value` overrides: typed replacement, additions, and problems reported at
// "--set:INDEX:COLUMN".
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "silofill/scene/overrides.hpp"
#include "silofill/scene/scene.hpp"

namespace {

using silofill::scene::load_default_scene;
using silofill::scene::load_scene_text;
using silofill::scene::LoadResult;

std::string dump(const LoadResult& r) {
  std::string out;
  for (const auto& d : r.problems) out += d.format() + "\n";
  return out.empty() ? "(no problems)\n" : out;
}

constexpr std::string_view kScene = "[silo]\nL = 200.0\nQ = 0.3\n\n[theory]\ntheta_rep_deg = 57\n";

LoadResult with(const std::vector<std::string>& overrides) {
  return load_scene_text(kScene, "t.toml", overrides);
}

TEST(scene_overrides, ReplaceValuesWithTheirTomlType) {
  auto r = with({"silo.L=300", "theory.points=500", "scene.name=\"run 1\"", "theory.rt_form=minus"});
  ASSERT_TRUE(r.scene) << dump(r);
  EXPECT_EQ(r.scene->theory.L, 300.0);
  EXPECT_EQ(r.scene->theory.points, 500);
  EXPECT_EQ(r.scene->name, "run 1");
  EXPECT_EQ(r.scene->theory.rt_form, silofill::continuum::RtForm::minus);  // a bare word is a string
}

// Issue 17 item 15: the last of two --set of one key used to win silently, even over an invalid first.
TEST(scene_overrides, OneKeyInTwoOverridesIsAnError) {
  for (const std::vector<std::string>& twice : {std::vector<std::string>{"silo.L=300", "silo.L=400"},
                                                std::vector<std::string>{"silo.L=abc", "silo.L=400"}}) {
    auto r = with(twice);
    EXPECT_FALSE(r.scene);
    ASSERT_EQ(r.problems.size(), 1u) << dump(r);
    EXPECT_EQ(
        r.problems[0].format(),
        "--set:2:1: silo.L: given twice on the command line (--set 1 and --set 2) (expected each key in "
        "one --set only)");
  }
}

TEST(scene_overrides, LayeredOverridesReplaceTheSameKeyOfTheBase) {
  EXPECT_EQ(
      silofill::scene::layered_overrides({"silo.L=300", "lattice.mu=0.2", "silo.Q=0.1"}, {"silo.L=400"}),
      (std::vector<std::string>{"lattice.mu=0.2", "silo.Q=0.1", "silo.L=400"}));
  auto r = with(silofill::scene::layered_overrides({"silo.L=300"}, {"silo.L=400"}));
  ASSERT_TRUE(r.scene) << dump(r);
  EXPECT_EQ(r.scene->theory.L, 400.0);
}

TEST(scene_overrides, ReplaceTheFilesValueInTheOtherUnit) {
  auto r = with({"theory.theta_rep=1.0"});
  ASSERT_TRUE(r.scene) << dump(r);
  EXPECT_EQ(r.scene->theory.theta_rep, 1.0);
  auto d = load_default_scene({"theory.theta_rep=0.5"});  // the default scene writes theta_rep_deg
  ASSERT_TRUE(d.scene) << dump(d);
  EXPECT_EQ(d.scene->theory.theta_rep, 0.5);
}

TEST(scene_overrides, TypeErrorAtTheValueColumn) {
  auto r = with({"silo.Q=0.2", "silo.L=abc"});
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].format(), "--set:2:8: silo.L: wrong type, got a string \"abc\" (expected a float)");
}

TEST(scene_overrides, NumberForAStringKeySaysHowToQuote) {
  auto r = with({"scene.name=2024"});
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].column, 12);
  EXPECT_EQ(r.problems[0].expected, "a string, quoted: --set 'scene.name=\"...\"'");
}

TEST(scene_overrides, RangeErrorAtTheValueColumn) {
  auto r = with({"lattice.mu=2"});
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].file, "--set");
  EXPECT_EQ(r.problems[0].line, 1);
  EXPECT_EQ(r.problems[0].column, 12);
  EXPECT_EQ(r.problems[0].message, "2 is not a probability");
}

TEST(scene_overrides, UnknownKeyAtColumnOne) {
  auto r = with({"silo.L=300", "theory.gama=2"});
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  const auto& d = r.problems[0];
  EXPECT_EQ(d.file, "--set");
  EXPECT_EQ(d.line, 2);
  EXPECT_EQ(d.column, 1);
  EXPECT_EQ(d.key, "theory.gama");
  EXPECT_NE(d.expected.find("did you mean 'gamma'?"), std::string::npos) << d.format();
}

TEST(scene_overrides, UnknownTable) {
  auto r = with({"lattic.mu=0.3"});
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].key, "lattic.mu");
  EXPECT_EQ(r.problems[0].message, "unknown table 'lattic'");
  EXPECT_NE(r.problems[0].expected.find("did you mean 'lattice'?"), std::string::npos);
}

TEST(scene_overrides, MalformedOverrides) {
  auto r = with({"silo.L", "=3", "silo=3", "L=3", "silo..L=3"});
  ASSERT_EQ(r.problems.size(), 5u) << dump(r);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(r.problems[i].line, i + 1);
    EXPECT_EQ(r.problems[i].column, 1);
  }
  EXPECT_EQ(r.problems[0].message, "missing '=' in --set 'silo.L'");
  EXPECT_EQ(r.problems[1].format(),
            "--set:2:1: empty key in --set '=3' (expected table.key=value, e.g. silo.L=300)");
  EXPECT_EQ(r.problems[2].message, "names the table [silo], not a key");
  EXPECT_EQ(r.problems[2].expected, "one of its keys: silo.L, silo.Q");
  EXPECT_NE(r.problems[3].expected.find("did you mean 'silo.L'?"), std::string::npos);
  EXPECT_EQ(r.problems[4].message, "malformed key 'silo..L'");
}

TEST(scene_overrides, AddAKeyAbsentFromTheFile) {
  auto r = with({"theory.flow=thick", "theory.theta_n_deg=45"});
  ASSERT_TRUE(r.scene) << dump(r);
  EXPECT_EQ(r.scene->theory.flow, silofill::continuum::FlowModel::thick);
  EXPECT_NEAR(r.scene->theory.theta_n, 0.78539816339744831, 1e-15);
}

TEST(scene_overrides, CreateTheMixtureTable) {
  auto r = load_scene_text("[silo]\nL = 200\n", "t.toml",
                           {"mixture.Q_up=0.15", "mixture.Q_dn=0.15", "mixture.theta_up_deg=57",
                            "mixture.theta_dn=0.5", "mixture.r=0.51"});
  ASSERT_TRUE(r.scene) << dump(r);
  ASSERT_TRUE(r.scene->is_mixture());
  EXPECT_EQ(r.scene->theory.Q, 0.3);
  EXPECT_EQ(r.scene->theory.mixture->theta_dn, 0.5);
  EXPECT_EQ(r.scene->theory.mixture->r, 0.51);
}

TEST(scene_overrides, IncompleteMixtureReportsMissingKeysAtTheOverride) {
  auto r = with({"silo.L=300", "mixture.Q_up=0.15"});
  ASSERT_EQ(r.problems.size(), 3u) << dump(r);
  for (const auto& d : r.problems) {
    EXPECT_EQ(d.file, "--set");
    EXPECT_EQ(d.line, 2);
    EXPECT_EQ(d.column, 1);
  }
  EXPECT_EQ(r.problems[0].key, "mixture.Q_dn");
}

TEST(scene_overrides, BothUnitsAmongTheOverridesAreGivenTwice) {
  auto r = with({"theory.theta_rep=1.0", "theory.theta_rep_deg=50"});
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].line, 2);
  EXPECT_EQ(r.problems[0].key, "theory.theta_rep_deg");
}

TEST(scene_overrides, FileProblemsComeFirst) {
  auto r = load_scene_text("[silo]\nL = -1\nQ = 0.3\n", "t.toml", {"silo.Q=x"});
  ASSERT_EQ(r.problems.size(), 2u) << dump(r);
  EXPECT_EQ(r.problems[0].file, "t.toml");
  EXPECT_EQ(r.problems[1].file, "--set");
}

TEST(scene_overrides, OverrideFixesABadFileValue) {
  // The file's value is replaced, not used, so it is not an error of the run.
  auto r = load_scene_text("[silo]\nL = -1\nQ = 0.3\n", "t.toml", {"silo.L=200"});
  ASSERT_TRUE(r.scene) << dump(r);
  EXPECT_EQ(r.scene->theory.L, 200.0);
}

TEST(scene_overrides, ValueCannotSmuggleInMoreKeys) {
  auto r = with({"silo.L=300\nQ = 5"});
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].message, "wrong type, got a string \"300\\x0aQ = 5\"");
}

TEST(scene_overrides, ArrayValueIsAWrongType) {
  auto r = with({"theory.v0=[1, 2]"});
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].message, "wrong type, got an array");
  EXPECT_EQ(r.problems[0].column, 11);
}

}  // namespace
