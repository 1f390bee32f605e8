// The `silofill` command as a user runs it: help, exit codes, outputs on disk.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "run_silofill.hpp"

namespace {

using silofill::testing::read_file;
using silofill::testing::run_silofill;
using silofill::testing::scratch_dir;
namespace fs = std::filesystem;

const std::string kSource = SILOFILL_SOURCE_DIR;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> data_lines(const std::string& csv) {
  std::vector<std::string> rows;
  for (const std::string& line : lines_of(csv))
    if (line.rfind("# ", 0) != 0) rows.push_back(line);
  return rows;
}

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"", "check", "theory", "run", "reproduce", "rt", "version", "scene-doc", "lattice",
                          "calibrate", "continuum", "bench", "bench continuum"}) {
    const auto r = run_silofill(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, NoSubcommandOrUnknownOptionIsUsageError) {
  EXPECT_EQ(run_silofill("").exit_code, 2);
  EXPECT_EQ(run_silofill("rt --nonsense").exit_code, 2);
  EXPECT_EQ(run_silofill("frobnicate").exit_code, 2);
}

TEST(Cli, VersionNamesTheLibraries) {
  const auto r = run_silofill("version");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* lib : {"silofill", "SUNDIALS 6.4", "GSL 2.7", "Eigen 3.4", "toml++", "CLI11"})
    EXPECT_NE(r.out.find(lib), std::string::npos) << lib;
}

TEST(Cli, RtPrintsFullPrecisionCsv) {
  const auto r =
      run_silofill("rt --Q 0.3 --L 200 --v0 0.9 --lambda 0.2 --gamma 1 --x 1e-300,0.5,100,200 --form minus");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = data_lines(r.out);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0], "x,R,status");
  EXPECT_EQ(rows[1], "1e-300,nan,no_solution");  // below the turning point x* = 1.58
  EXPECT_EQ(rows[2], "0.5,nan,no_solution");
  EXPECT_EQ(rows[4], "200,0.33333333333333331,ok");  // R(L) = Q/v0, 17 significant digits
  EXPECT_NE(r.out.find("# kappa = lambda/(L gamma) = 0.001"), std::string::npos);
}

TEST(Cli, RtHardCaseSevenThroughTheCommandLine) {
  // kappa = 1e-3 with L = 1, gamma = 1, lambda = 1e-3, Q = v0 = 1: R = rho at eta = x = 0.8
  const auto plus = run_silofill("rt --no-comments --Q 1 --L 1 --v0 1 --lambda 1e-3 --gamma 1 --x 0.8");
  const auto minus =
      run_silofill("rt --no-comments --Q 1 --L 1 --v0 1 --lambda 1e-3 --gamma 1 --x 0.8 --form minus");
  ASSERT_EQ(plus.exit_code, 0);
  const auto p = lines_of(plus.out), m = lines_of(minus.out);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0], "x,R,status");
  EXPECT_NEAR(std::stod(p[1].substr(p[1].find(',') + 1)), 0.800222865, 1e-9);
  EXPECT_NEAR(std::stod(m[1].substr(m[1].find(',') + 1)), 0.799776577, 1e-9);
}

TEST(Cli, RtRanges) {
  const auto lin = run_silofill("rt --no-comments --Q 1 --L 10 --v0 1 --lambda 0 --gamma 1 --range 1:10:10");
  ASSERT_EQ(lin.exit_code, 0) << lin.err;
  const auto rows = lines_of(lin.out);
  ASSERT_EQ(rows.size(), 11u);
  EXPECT_EQ(rows[3], "3,0.29999999999999999,ok");
  const auto geo =
      run_silofill("rt --no-comments --Q 1 --L 1 --v0 1 --lambda 0.01 --gamma 1 --logrange 1e-300:1:7");
  ASSERT_EQ(geo.exit_code, 0) << geo.err;
  EXPECT_EQ(lines_of(geo.out).size(), 8u);
  EXPECT_EQ(lines_of(geo.out)[1].substr(0, 7), "1e-300,");
}

TEST(Cli, RtBadInputIsExitTwoWithMessage) {
  struct Case {
    std::string args, needle;
  };
  for (const Case& c : std::vector<Case>{
           {"--Q -1 --L 1 --v0 1 --lambda 0 --gamma 1 --x 0.5", "--Q"},
           {"--Q 1 --L 0 --v0 1 --lambda 0 --gamma 1 --x 0.5", "--L"},
           {"--Q 1 --L 1 --v0 1 --lambda 0 --gamma 1 --x 0", "outside (0, L]"},
           {"--Q 1 --L 1 --v0 1 --lambda 0 --gamma 1 --x 2", "outside (0, L]"},
           {"--Q 1 --L 1 --v0 1 --lambda 0 --gamma 1", "exactly one of"},
           {"--Q 1 --L 1 --v0 1 --lambda 0 --gamma 1 --range 1:2", "a:b:n"},
           {"--Q 1 --L 1 --v0 1 --lambda 0 --gamma 1 --x 0.5 --form sideways", "form"},
           {"--Q 1 --L 1 --v0 1 --lambda 0 --gamma 1 --x abc", "abc"},
       }) {
    const auto r = run_silofill("rt " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(data_lines(r.out).empty()) << "no CSV on bad input: " << r.out;
  }
}

TEST(Cli, TheoryWritesProfilesWithEveryParameter) {
  const fs::path dir = scratch_dir("theory");
  const auto r =
      run_silofill("theory " + kSource + "/data/scenes/default.toml --out " + dir.string() + " --no-plot");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_file(dir / "profiles.csv");
  for (const char* key : {"silo.L = 200", "silo.Q = 0.29999999999999999", "theory.v0", "theory.gamma",
                          "theory.theta_rep = 0.99483767363676778", "theory.lambda", "theory.rt_form = paper",
                          "lattice.epsilon", "git "})
    EXPECT_NE(csv.find(key), std::string::npos) << key;
  const auto rows = data_lines(csv);
  EXPECT_EQ(rows[0], "x,h,theta,R,v,status");
  EXPECT_EQ(rows.size(), 201u);
  EXPECT_FALSE(fs::exists(dir / "profiles.png"));
  fs::remove_all(dir);
}

TEST(Cli, TheoryOfAMixtureHasSpeciesColumns) {
  const fs::path dir = scratch_dir("mixture");
  const auto r =
      run_silofill("theory " + kSource + "/data/scenes/paper-mixture-B.toml --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = data_lines(read_file(dir / "profiles.csv"));
  EXPECT_EQ(rows[0], "x,h,theta,R,v,R_up,R_dn,phi_up,phi_dn,status");
  EXPECT_TRUE(fs::exists(dir / "profiles.png"));
  fs::remove_all(dir);
}

TEST(Cli, OverridesReachTheOutputAndAreValidated) {
  const fs::path dir = scratch_dir("override");
  const auto ok =
      run_silofill("theory --set silo.L=50 --set theory.points=11 --out " + dir.string() + " --no-plot");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const std::string csv = read_file(dir / "profiles.csv");
  EXPECT_NE(csv.find("silo.L = 50"), std::string::npos);
  EXPECT_EQ(data_lines(csv).size(), 12u);
  const auto bad = run_silofill("theory --set silo.L=-5 --out " + dir.string() + "/bad --no-plot");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("silo.L"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad" / "profiles.csv"));
  fs::remove_all(dir);
}

TEST(Cli, CheckReportsProblemsWithPositionAndExitTwo) {
  const fs::path dir = scratch_dir("check");
  const fs::path bad = dir / "bad.toml";
  std::ofstream(bad) << "[silo]\nL = -1\nQ = 0.3\n[lattice]\nepsilon = 1.5\n";
  const auto r = run_silofill("check " + bad.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad.string() + ":2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(bad.string() + ":5:"), std::string::npos) << r.err;
  EXPECT_EQ(lines_of(r.err).size(), 2u) << r.err;
  const auto good = run_silofill("check " + kSource + "/data/scenes/default.toml");
  EXPECT_EQ(good.exit_code, 0) << good.err;
  EXPECT_EQ(run_silofill("check " + (dir / "missing.toml").string()).exit_code, 2);
  fs::remove_all(dir);
}

TEST(Cli, RunOnTheDefaultSceneWritesEverything) {
  const fs::path dir = scratch_dir("run");
  // `silofill run` without a scene: the built-in run default, mixture-small (lattice + continuum + compare).
  const auto r = run_silofill("run --threads 2 --bootstrap 20 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"summary.json", "report.md", "fig3a.png", "fig5.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const std::string json = read_file(dir / "summary.json");
  EXPECT_NE(json.find("\"silo.L\": \"60\""), std::string::npos) << json;
  EXPECT_NE(r.out.find("scene 'mixture-small'"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Cli, SceneDocMatchesDocsFile) {
  const auto r = run_silofill("scene-doc");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, read_file(kSource + "/docs/scenes.md"));
}

}  // namespace
