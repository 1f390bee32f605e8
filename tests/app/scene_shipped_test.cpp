// silofill/scene/shipped.hpp: the shipped scenes and sweeps by name, and what a SCENE argument names.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "silofill/scene/scene.hpp"
#include "silofill/scene/shipped.hpp"

namespace {

namespace fs = std::filesystem;
using silofill::scene::find_shipped;
using silofill::scene::shipped_files;

const fs::path kSource(SILOFILL_SOURCE_DIR);

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

// A scratch scenes directory: two scenes whose names sort differently from their file names, a file that
// does not parse, and a file that is not TOML.
class ShippedDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("silofill-shipped-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "scenes");
    write(scenes() / "mono-small.toml", "[scene]\ndescription = \"the small one\"\n");
    write(scenes() / "mono.toml", "[scene]\ndescription = \"the big one\"\n");
    write(scenes() / "broken.toml", "[scene\n");
    write(scenes() / "notes.txt", "not a scene\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path scenes() const { return dir_ / "scenes"; }
  fs::path dir_;
};

std::string error_of(const std::variant<fs::path, std::string>& found) {
  return std::holds_alternative<std::string>(found) ? std::get<std::string>(found) : "";
}

TEST_F(ShippedDir, ListsTheTomlFilesByNameWithTheirDescriptions) {
  const auto files = shipped_files(scenes(), "scene");
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].name, "broken");
  EXPECT_EQ(files[1].name, "mono");  // before mono-small, though "mono-small.toml" < "mono.toml"
  EXPECT_EQ(files[2].name, "mono-small");
  EXPECT_EQ(files[1].description, "the big one");
  EXPECT_EQ(files[2].description, "the small one");
  EXPECT_TRUE(files[1].problem.empty());
  EXPECT_EQ(files[0].description, "");
  EXPECT_NE(files[0].problem.find("syntax error at line 1"), std::string::npos) << files[0].problem;
}

TEST_F(ShippedDir, AMissingDirectoryListsNothing) {
  EXPECT_TRUE(shipped_files(dir_ / "sweeps", "sweep").empty());
}

TEST_F(ShippedDir, ANameWithOrWithoutTheExtensionNamesTheShippedFile) {
  for (const std::string name : {"mono", "mono.toml"}) {
    const auto found = find_shipped(name, scenes(), "scene");
    ASSERT_TRUE(std::holds_alternative<fs::path>(found)) << name << ": " << error_of(found);
    EXPECT_EQ(std::get<fs::path>(found), scenes() / "mono.toml");
  }
}

TEST_F(ShippedDir, AFilePathWinsOverAName) {
  fs::create_directories(dir_ / "mine");
  write(dir_ / "mine" / "mono.toml", "[scene]\ndescription = \"my own\"\n");
  const fs::path own = dir_ / "mine" / "mono.toml";
  const auto found = find_shipped(own.string(), scenes(), "scene");
  ASSERT_TRUE(std::holds_alternative<fs::path>(found)) << error_of(found);
  EXPECT_EQ(std::get<fs::path>(found), own);

  // A file named like a shipped scene in the working directory wins too.
  const fs::path before = fs::current_path();
  fs::current_path(dir_ / "mine");
  const auto relative = find_shipped("mono.toml", scenes(), "scene");
  fs::current_path(before);
  ASSERT_TRUE(std::holds_alternative<fs::path>(relative)) << error_of(relative);
  EXPECT_EQ(std::get<fs::path>(relative), fs::path("mono.toml"));
}

TEST_F(ShippedDir, AnUnknownNameIsAnErrorThatListsTheNames) {
  const std::string error = error_of(find_shipped("mnoo", scenes(), "scene"));
  EXPECT_NE(error.find("'mnoo' is neither a file nor the name of a shipped scene"), std::string::npos)
      << error;
  EXPECT_NE(error.find(scenes().string()), std::string::npos) << error;
  EXPECT_NE(error.find(": broken, mono, mono-small"), std::string::npos) << error;
  EXPECT_EQ(error.find("notes"), std::string::npos) << error;
}

TEST_F(ShippedDir, APathThatDoesNotExistIsNotLookedUpByName) {
  EXPECT_EQ(error_of(find_shipped("elsewhere/mono", scenes(), "scene")), "no file elsewhere/mono");
}

TEST_F(ShippedDir, ADirectoryIsNotAScene) {
  EXPECT_EQ(error_of(find_shipped(scenes().string(), scenes(), "scene")),
            scenes().string() + " is a directory, not a scene file");
}

TEST_F(ShippedDir, WithoutShippedDataTheErrorSaysSo) {
  EXPECT_EQ(error_of(find_shipped("mono", std::nullopt, "scene")),
            "'mono' is neither a file nor the name of a shipped scene (no shipped data found beside the "
            "program)");
  EXPECT_EQ(error_of(find_shipped("mono", dir_ / "empty", "sweep")),
            "'mono' is neither a file nor the name of a shipped sweep (" + (dir_ / "empty").string() +
                " holds none)");
}

// What `silofill scenes` lists for the source tree's scenes is what the loader reads from each file.
TEST(ShippedScenes, DescriptionsAreTheLoadersForEveryShippedScene) {
  const auto files = shipped_files(kSource / "data/scenes", "scene");
  ASSERT_GE(files.size(), 10u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.name);
    EXPECT_TRUE(f.problem.empty()) << f.problem;
    const auto loaded = silofill::scene::load_scene_file(f.file);
    ASSERT_TRUE(loaded.scene.has_value());
    EXPECT_EQ(f.description, loaded.scene->description);
    EXPECT_FALSE(f.description.empty());
  }
}

TEST(ShippedSweeps, EveryShippedSweepHasADescription) {
  const auto files = shipped_files(kSource / "data/sweeps", "sweep");
  ASSERT_GE(files.size(), 5u);
  for (const auto& f : files) {
    EXPECT_TRUE(f.problem.empty()) << f.name << ": " << f.problem;
    EXPECT_FALSE(f.description.empty()) << f.name;
  }
}

}  // namespace
