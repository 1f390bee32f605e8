// lattice.rules: the rule set whose defaults the [lattice] keys not given take. "runners" (the default) is
// data/scenes/runners.toml's rule keys; "old-model" is the lattice library's own defaults (the first
// calibration), so that every earlier result can be reproduced; a key given in the file or by --set wins.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "silofill/scene/scene.hpp"

namespace {

using silofill::lattice::LatticeParams;
using silofill::scene::load_scene_file;
using silofill::scene::load_scene_text;
using silofill::scene::Scene;

constexpr std::string_view kSilo = "[silo]\nL = 100\nQ = 0.3\n";

Scene load(std::string text, const std::vector<std::string>& sets = {}) {
  auto r = load_scene_text(text, "t.toml", sets);
  EXPECT_TRUE(r.problems.empty()) << (r.problems.empty() ? "" : r.problems.front().format());
  return r.scene.value_or(Scene{});
}

// The [lattice] part of the resolved parameters: what every output records.
std::vector<std::pair<std::string, std::string>> lattice_keys(const Scene& s) {
  std::vector<std::pair<std::string, std::string>> out;
  for (auto& kv : silofill::scene::resolved_parameters(s))
    if (kv.first.rfind("lattice.", 0) == 0 && kv.first != "lattice.rules") out.push_back(kv);
  return out;
}

TEST(scene_rules_preset, OldModelIsTheLatticeLibrarysDefaults) {
  const Scene s = load(std::string(kSilo) + "[lattice]\nrules = \"old-model\"\n");
  const LatticeParams d;
  EXPECT_EQ(s.lattice_rules, "old-model");
  EXPECT_EQ(s.lattice.g, d.g);
  EXPECT_EQ(s.lattice.reflection, d.reflection);
  EXPECT_EQ(s.lattice.feed, d.feed);
  EXPECT_EQ(s.lattice.erosion_on, d.erosion_on);
  EXPECT_EQ(s.lattice.loose_until, d.loose_until);
  EXPECT_EQ(s.lattice.loose_steps, d.loose_steps);
  EXPECT_EQ(s.lattice.erosion_release, d.erosion_release);
  EXPECT_EQ(s.lattice.loose_node, d.loose_node);
  EXPECT_EQ(s.lattice.rest_fall, d.rest_fall);
  EXPECT_EQ(s.lattice.steady_from, d.steady_from);
  EXPECT_EQ(s.lattice.flight_rows, d.flight_rows);
}

TEST(scene_rules_preset, RunnersAreTheDefaultAndRunnersTomlSpellsThemOut) {
  const Scene plain = load(std::string(kSilo) + "[lattice]\nmu = 0.25\n");
  EXPECT_EQ(plain.lattice_rules, "runners");
  EXPECT_TRUE(plain.lattice.erosion_on);
  EXPECT_EQ(plain.lattice.erosion_release, silofill::lattice::ErosionRelease::run);
  // runners.toml at the same silo, particles, members and seed resolves to the same lattice.
  auto r = load_scene_file(std::string(SILOFILL_SOURCE_DIR) + "/data/scenes/runners.toml",
                           {"lattice.particles=20000", "lattice.members=4"});
  ASSERT_TRUE(r.scene) << r.problems.front().format();
  EXPECT_EQ(lattice_keys(*r.scene), lattice_keys(plain));
}

TEST(scene_rules_preset, AKeyGivenWinsOverTheRulesInTheFileAndBySet) {
  const Scene file = load(std::string(kSilo) + "[lattice]\nrules = \"old-model\"\ng = 0.5\n");
  EXPECT_EQ(file.lattice.g, 0.5);
  EXPECT_EQ(file.lattice.reflection, LatticeParams{}.reflection);
  // --set lattice.rules switches a file's defaults, and keys the file gives stay.
  const Scene set =
      load(std::string(kSilo) + "[lattice]\nreflection = \"slide\"\n", {"lattice.rules=old-model"});
  EXPECT_EQ(set.lattice.reflection, silofill::lattice::Reflection::slide);
  EXPECT_EQ(set.lattice.g, LatticeParams{}.g);
  EXPECT_FALSE(set.lattice.erosion_on);
}

TEST(scene_rules_preset, AnUnknownRuleSetIsAClearError) {
  auto r = load_scene_text(std::string(kSilo) + "[lattice]\nrules = \"runner\"\n", "t.toml");
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems.front().key, "lattice.rules");
  EXPECT_NE(r.problems.front().format().find("\"runners\""), std::string::npos)
      << r.problems.front().format();
}

}  // namespace
