// The shipped scene files, the built-in default, resolved_parameters and docs/scenes.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "silofill/scene/scene.hpp"

namespace {

namespace fs = std::filesystem;
using silofill::scene::LoadResult;
using silofill::scene::Scene;

const fs::path kSource(SILOFILL_SOURCE_DIR);

std::string dump(const LoadResult& r) {
  std::string out;
  for (const auto& d : r.problems) out += d.format() + "\n";
  return out.empty() ? "(no problems)\n" : out;
}

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<fs::path> shipped_scenes() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kSource / "data/scenes"))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

Scene load_shipped(const std::string& name) {
  auto r = silofill::scene::load_scene_file(kSource / "data/scenes" / name);
  EXPECT_TRUE(r.scene) << dump(r);
  return r.scene.value_or(Scene{});
}

TEST(scene_files, DefaultSceneTextEqualsTheFile) {
  EXPECT_EQ(silofill::scene::default_scene_text(), read(kSource / "data/scenes/default.toml"));
}

TEST(scene_files, DefaultSceneLoads) {
  auto r = silofill::scene::load_default_scene();
  ASSERT_TRUE(r.scene) << dump(r);
  EXPECT_EQ(r.scene->name, "default");
  EXPECT_EQ(r.scene->source, "<built-in default>");
  EXPECT_EQ(r.scene->theory.L, 200.0);
  EXPECT_EQ(r.scene->theory.lambda, 0.1);
  EXPECT_EQ(r.scene->theory.theta_rep, 0.99483767363676778);
}

TEST(scene_files, DefaultSceneOverrideProblemsNameTheOverride) {
  auto r = silofill::scene::load_default_scene({"silo.L=0"});
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].format(), "--set:1:8: silo.L: 0 is out of range (expected L > 0)");
}

TEST(scene_files, EveryShippedSceneLoadsWithoutProblems) {
  const auto files = shipped_scenes();
  EXPECT_GE(files.size(), 4u);
  for (const auto& f : files) {
    auto r = silofill::scene::load_scene_file(f);
    EXPECT_TRUE(r.scene) << f << ":\n" << dump(r);
    // Each file names itself, so outputs say which scene they came from even when copied elsewhere.
    if (r.scene) {
      EXPECT_EQ(r.scene->name, f.stem().string());
    }
  }
}

TEST(scene_files, PaperMixturesHaveThePapersAngleDifferencesAndExponents) {
  const Scene b = load_shipped("paper-mixture-B.toml");
  ASSERT_TRUE(b.is_mixture());
  EXPECT_NEAR(b.theory.mixture->theta_up, 0.99483767363676778, 1e-15);
  EXPECT_NEAR(b.theory.mixture->theta_up - b.theory.mixture->theta_dn, 0.5, 1e-15);
  EXPECT_EQ(b.theory.mixture->r, 0.51);
  EXPECT_EQ(b.theory.mixture->Q_up, 0.15);
  EXPECT_EQ(b.theory.mixture->Q_dn, 0.15);
  EXPECT_EQ(b.theory.L, 200.0);
  EXPECT_EQ(b.theory.Q, 0.3);

  const Scene a = load_shipped("paper-mixture-A.toml");
  ASSERT_TRUE(a.is_mixture());
  EXPECT_NEAR(a.theory.mixture->theta_up - a.theory.mixture->theta_dn, 0.15, 1e-15);
  EXPECT_EQ(a.theory.mixture->r, 0.19);
}

// The lattice mixtures (issue 5): the paper's pair for A, the calibrated pair for B (docs/calibration.md),
// half and half, at the paper's scale; the cross frictions resolve to the mover's own value.
TEST(scene_files, LatticeMixtureScenes) {
  for (const char* name : {"mixture-A.toml", "mixture-B.toml", "mixture-small.toml"}) {
    const Scene s = load_shipped(name);
    ASSERT_TRUE(s.is_mixture()) << name;
    EXPECT_EQ(s.lattice.mu_up, 0.25) << name;
    EXPECT_EQ(s.theory.mixture->Q_up, s.theory.mixture->Q_dn) << name;
    const auto params = silofill::scene::resolved_parameters(s);
    auto value = [&](const std::string& key) {
      for (const auto& [k, v] : params)
        if (k == key) return v;
      return std::string("<missing>");
    };
    EXPECT_EQ(value("lattice.mu_up_dn"), "0.25") << name;
    EXPECT_EQ(value("lattice.mu_dn_up"), value("lattice.mu_dn")) << name;
  }
  const Scene a = load_shipped("mixture-A.toml"), b = load_shipped("mixture-B.toml");
  EXPECT_EQ(a.lattice.mu_dn, 0.152);
  EXPECT_EQ(b.lattice.mu_dn, 0.0661);
  for (const Scene* s : {&a, &b}) {
    EXPECT_EQ(s->lattice.particles, 240000);  // 6 L^2: the runners rules' dense piles
    EXPECT_GE(s->lattice.members, 20);
  }
  // A one-species scene has no species frictions.
  for (const auto& [k, v] : silofill::scene::resolved_parameters(load_shipped("mono.toml")))
    if (k.rfind("lattice.mu_up", 0) == 0 || k.rfind("lattice.mu_dn", 0) == 0) {
      EXPECT_EQ(v, "none") << k;
    }
}

TEST(scene_files, ThickFlowScene) {
  const Scene t = load_shipped("thick-flow.toml");
  EXPECT_EQ(t.theory.flow, silofill::continuum::FlowModel::thick);
  EXPECT_NEAR(t.theory.theta_n, 0.99483767363676778, 1e-15);
  EXPECT_EQ(t.theory.lambda, 0.0);
}

TEST(scene_files, ReferenceListsEveryShippedSceneWithItsDescription) {
  const std::string md = silofill::scene::scene_reference_markdown();
  std::size_t rows = 0;
  for (const auto& f : shipped_scenes()) {
    const Scene s = load_shipped(f.filename().string());
    const std::string row = "| `data/scenes/" + f.filename().string() + "` | " + s.description + " |\n";
    EXPECT_NE(md.find(row), std::string::npos) << "docs/scenes.md lacks the row\n" << row;
    ++rows;
  }
  // No row for a scene that is not shipped.
  std::size_t listed = 0;
  for (auto pos = md.find("| `data/scenes/"); pos != std::string::npos;
       pos = md.find("| `data/scenes/", pos + 1))
    ++listed;
  EXPECT_EQ(listed, rows);
}

TEST(scene_files, DocsMatchGeneratedText) {
  const fs::path docs = kSource / "docs/scenes.md";
  const std::string generated = silofill::scene::scene_reference_markdown();
  // Regenerate with: SILOFILL_UPDATE_DOCS=1 ctest --test-dir BUILD -R scene_files.DocsMatchGeneratedText
  if (const char* update = std::getenv("SILOFILL_UPDATE_DOCS"); update && std::string(update) == "1") {
    std::ofstream(docs, std::ios::binary) << generated;
  }
  EXPECT_EQ(read(docs), generated)
      << "docs/scenes.md is out of date; regenerate it with SILOFILL_UPDATE_DOCS=1 and this test";
}

TEST(scene_files, ReferenceDocumentsEveryKey) {
  const std::string md = silofill::scene::scene_reference_markdown();
  for (const auto& [key, value] :
       silofill::scene::resolved_parameters(load_shipped("paper-mixture-B.toml"))) {
    if (key == "scene.source") continue;  // not a key of the file
    const std::string name = key.substr(key.find('.') + 1);
    EXPECT_NE(md.find("| `" + name + "`"), std::string::npos) << key;
  }
  EXPECT_NE(md.find("### [mixture]"), std::string::npos);
  EXPECT_NE(md.find("exits with status 2"), std::string::npos);
}

std::vector<std::string> keys_of(const std::vector<std::pair<std::string, std::string>>& params) {
  std::vector<std::string> keys;
  for (const auto& kv : params) keys.push_back(kv.first);
  return keys;
}

TEST(scene_files, ResolvedParametersContainEveryKeyInSchemaOrder) {
  auto r = silofill::scene::load_default_scene();
  ASSERT_TRUE(r.scene) << dump(r);
  const auto params = silofill::scene::resolved_parameters(*r.scene);
  const std::vector<std::string> want = {"scene.name",
                                         "scene.description",
                                         "scene.source",
                                         "silo.L",
                                         "silo.Q",
                                         "theory.v0",
                                         "theory.gamma",
                                         "theory.theta_rep",
                                         "theory.lambda",
                                         "theory.rt_form",
                                         "theory.flow",
                                         "theory.theta_n",
                                         "theory.slope",
                                         "theory.x_min",
                                         "theory.points",
                                         "lattice.rules",
                                         "lattice.epsilon",
                                         "lattice.mu",
                                         "lattice.mu_wall",
                                         "lattice.g",
                                         "lattice.g_rest",
                                         "lattice.g_loose",
                                         "lattice.gravity",
                                         "lattice.collisions",
                                         "lattice.reflection",
                                         "lattice.stop_site",
                                         "lattice.support",
                                         "lattice.wall_support",
                                         "lattice.rest_fall",
                                         "lattice.injection",
                                         "lattice.rest_rule",
                                         "lattice.erosion",
                                         "lattice.loose_until",
                                         "lattice.loose_steps",
                                         "lattice.erosion_spread",
                                         "lattice.erosion_reach",
                                         "lattice.erosion_release",
                                         "lattice.run_mature",
                                         "lattice.loose_node",
                                         "lattice.feed",
                                         "lattice.drop_height",
                                         "lattice.rest_capacity",
                                         "lattice.mu_up",
                                         "lattice.mu_dn",
                                         "lattice.mu_up_dn",
                                         "lattice.mu_dn_up",
                                         "lattice.particles",
                                         "lattice.members",
                                         "lattice.seed",
                                         "lattice.sample_rows",
                                         "lattice.slope_window",
                                         "lattice.steady_after",
                                         "lattice.steady_from",
                                         "lattice.flight_rows"};
  // The tables before [continuum] exactly, in schema order; [continuum] (the PDE integration) comes last.
  const std::vector<std::string> keys = keys_of(params);
  ASSERT_GE(keys.size(), want.size());
  EXPECT_EQ(std::vector<std::string>(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(want.size())),
            want);
  for (std::size_t i = want.size(); i < keys.size(); ++i)
    EXPECT_EQ(keys[i].rfind("continuum.", 0), 0u) << keys[i];
  auto value = [&](const std::string& key) {
    for (const auto& [k, v] : params)
      if (k == key) return v;
    return std::string("<missing>");
  };
  EXPECT_EQ(value("scene.name"), "default");
  EXPECT_EQ(value("scene.source"), "<built-in default>");
  EXPECT_EQ(value("silo.L"), "200");
  EXPECT_EQ(value("silo.Q"), "0.29999999999999999");  // 17 significant digits
  EXPECT_EQ(value("theory.theta_rep"), "0.99483767363676778");
  EXPECT_EQ(value("theory.rt_form"), "paper");
  EXPECT_EQ(value("theory.theta_n"), "none");
  EXPECT_EQ(value("theory.points"), "200");
}

TEST(scene_files, ResolvedParametersOfAMixture) {
  const auto params = silofill::scene::resolved_parameters(load_shipped("paper-mixture-B.toml"));
  const auto keys = keys_of(params);
  const std::vector<std::string> mixture(keys.begin() + 15, keys.begin() + 20);
  EXPECT_EQ(mixture, (std::vector<std::string>{"mixture.Q_up", "mixture.Q_dn", "mixture.theta_up",
                                               "mixture.theta_dn", "mixture.r"}));
  EXPECT_EQ(params.at(19).second, "0.51000000000000001");
  EXPECT_EQ(params.at(4).second, "0.29999999999999999");  // silo.Q = Q_up + Q_dn

  auto r = silofill::scene::load_scene_text(
      "[silo]\nL = 200\n[mixture]\nQ_up = 0.1\nQ_dn = 0.1\ntheta_up = 1\ntheta_dn = 0.5\n", "auto.toml");
  ASSERT_TRUE(r.scene) << dump(r);
  EXPECT_EQ(silofill::scene::resolved_parameters(*r.scene).at(19).second, "auto");
}

}  // namespace
