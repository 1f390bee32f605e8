// The shipped sweeps (data/sweeps/*.toml, issue 9): each loads, and every point's scene loads without a
// problem, so that `silofill sweep` on them never stops at its check.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "silofill/scene/scene.hpp"
#include "sweep_spec.hpp"

namespace {

namespace fs = std::filesystem;
using namespace silofill::study;
using silofill::scene::Diagnostic;
using silofill::scene::load_scene_file;
using silofill::scene::LoadResult;

TEST(SweepFiles, EveryShippedSweepAndEveryPointOfItLoads) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(SILOFILL_SOURCE_DIR) / "data/sweeps"))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 4u);
  for (const fs::path& f : files) {
    std::vector<Diagnostic> problems;
    const std::optional<SweepSpec> spec = load_sweep(f, problems);
    ASSERT_TRUE(spec) << f << ": " << (problems.empty() ? "" : problems.front().format());
    ASSERT_TRUE(spec->scene) << f << ": the shipped sweeps name their scene";
    EXPECT_FALSE(spec->against.empty()) << f;
    for (const SweepPoint& p : sweep_points(*spec)) {
      const LoadResult r = load_scene_file(*spec->scene, p.overrides);
      EXPECT_TRUE(r.scene && r.problems.empty())
          << f << " point " << p.index << " (" << p.label
          << "): " << (r.problems.empty() ? "" : r.problems.front().format());
    }
  }
}

}  // namespace
