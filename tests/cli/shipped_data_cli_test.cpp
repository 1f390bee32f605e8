// The shipped data as a user meets it (issue 20): `silofill scenes`, a scene or sweep named instead of a
// path, and the manual page the build writes from the commands' own --help.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "run_silofill.hpp"

namespace {

namespace fs = std::filesystem;
using silofill::testing::read_file;
using silofill::testing::run_silofill;
using silofill::testing::scratch_dir;

const fs::path kSource(SILOFILL_SOURCE_DIR);
const fs::path kBuild = fs::path(SILOFILL_BINARY).parent_path();

std::vector<std::string> stems_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  return names;
}

TEST(ShippedDataCli, ScenesListsEveryShippedSceneAndSweepFromTheBuildTree) {
  const auto r = run_silofill("scenes");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Scenes in " + (kBuild / "share/silofill/scenes").string()), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("Sweeps in " + (kBuild / "share/silofill/sweeps").string()), std::string::npos)
      << r.out;
  for (const auto& name : stems_in(kSource / "data/scenes"))
    EXPECT_TRUE(std::regex_search(r.out, std::regex("\n  " + name + " +[A-Z]"))) << name << "\n" << r.out;
  for (const auto& name : stems_in(kSource / "data/sweeps"))
    EXPECT_TRUE(std::regex_search(r.out, std::regex("\n  " + name + " +[a-zA-Z]"))) << name << "\n" << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\n  mixture-B +Lattice mixture B: mu_up = 0\\.25")))
      << r.out;
}

TEST(ShippedDataCli, ASceneByNameRunsTheShippedFile) {
  const auto dir = scratch_dir("by-name");
  const auto by_name = run_silofill("theory paper-mixture-A --no-plot --out " + (dir / "name").string());
  ASSERT_EQ(by_name.exit_code, 0) << by_name.err;
  const auto by_path = run_silofill("theory " + (kSource / "data/scenes/paper-mixture-A.toml").string() +
                                    " --no-plot --out " + (dir / "path").string());
  ASSERT_EQ(by_path.exit_code, 0) << by_path.err;
  // The headers differ in the command and the scene's path; the columns are the same scene's.
  const auto columns = [](const std::string& csv) { return csv.substr(csv.find("\nx,h,")); };
  const std::string by_name_csv = read_file(dir / "name/profiles.csv");
  ASSERT_GT(by_name_csv.size(), 1000u);
  EXPECT_EQ(columns(by_name_csv), columns(read_file(dir / "path/profiles.csv")));
  EXPECT_NE(by_name_csv.find("# scene: paper-mixture-A (" +
                             (kBuild / "share/silofill/scenes/paper-mixture-A.toml").string() + ")"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(ShippedDataCli, AnUnknownNameIsABadInputThatListsTheNames) {
  const auto r = run_silofill("run mixure-B");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("scene: 'mixure-B' is neither a file nor the name of a shipped scene; the shipped "
                       "scenes (in " +
                       (kBuild / "share/silofill/scenes").string() + ") are: continuum-closureA, "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(", mixture-B, "), std::string::npos) << r.err;
  const auto sweep = run_silofill("sweep psy --out " + (fs::temp_directory_path() / "never").string());
  EXPECT_EQ(sweep.exit_code, 2);
  EXPECT_NE(sweep.err.find("'psy' is neither a file nor the name of a shipped sweep"), std::string::npos)
      << sweep.err;
  EXPECT_NE(sweep.err.find("example-small, psi, q-ratio"), std::string::npos) << sweep.err;
}

TEST(ShippedDataCli, CheckTakesNamesToo) {
  const auto r = run_silofill("check mono mixture-B.toml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find((kBuild / "share/silofill/scenes/mono.toml").string() + ": ok"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find((kBuild / "share/silofill/scenes/mixture-B.toml").string() + ": ok"),
            std::string::npos)
      << r.out;
  // A file that is neither is check's own problem, reported beside the others'.
  const auto missing = run_silofill("check mono no-such-scene.toml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.out.find("mono.toml: ok"), std::string::npos) << missing.out;
  EXPECT_NE(missing.err.find("no-such-scene.toml:1:1: "), std::string::npos) << missing.err;
}

// Every subcommand `silofill --help` lists, and the nested `bench` ones, has its section, holding its help.
TEST(ShippedDataCli, TheManPageHasASectionForEveryCommand) {
  const auto help = run_silofill("--help");
  const auto page = run_silofill("man-page");
  ASSERT_EQ(page.exit_code, 0) << page.err;
  const auto listed = help.out.substr(help.out.find("Subcommands:"));
  const std::regex command("\n  ([a-z-]+) ");
  int sections = 0;
  for (std::sregex_iterator it(listed.begin(), listed.end(), command), end; it != end; ++it, ++sections) {
    const std::string name = (*it)[1];
    std::string escaped = std::regex_replace(name, std::regex("-"), "\\-");
    EXPECT_NE(page.out.find(".SS \"silofill " + escaped + "\"\n"), std::string::npos) << name;
    EXPECT_NE(page.out.find("Usage: silofill " + escaped + " "), std::string::npos) << name;
  }
  EXPECT_EQ(sections, 17);  // check ... man-page: a regex that stopped matching would find none
  EXPECT_NE(page.out.find(".SS \"silofill bench lattice\"\n"), std::string::npos);
  EXPECT_NE(page.out.find(".SS \"silofill bench continuum\"\n"), std::string::npos);
  EXPECT_NE(page.out.find("\\-\\-max\\-members"), std::string::npos);  // bench lattice's own option
}

TEST(ShippedDataCli, TheManPageRendersWithoutWarnings) {
  const auto r = run_silofill("man-page | groff -man -Tutf8 -ww -z");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

// The page the build installs is `silofill man-page` of the built program, gzip'ed.
TEST(ShippedDataCli, TheBuiltManPageIsTheProgramsOwn) {
  const fs::path built = kBuild / "share/man/man1/silofill.1.gz";
  ASSERT_TRUE(fs::is_regular_file(built)) << built;
  const auto dir = scratch_dir("man-page");
  ASSERT_EQ(std::system(("zcat " + built.string() + " > " + (dir / "silofill.1").string()).c_str()), 0);
  const auto page = run_silofill("man-page");
  ASSERT_EQ(page.exit_code, 0) << page.err;
  EXPECT_EQ(read_file(dir / "silofill.1"), page.out);
  fs::remove_all(dir);
}

}  // namespace
