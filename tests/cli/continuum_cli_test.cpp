// `silofill continuum` and `silofill bench continuum` as a user runs them: outputs, the summary's keys,
// the Newton method, the matrix closure's stratigraphy, and errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "run_silofill.hpp"

namespace {

using silofill::testing::read_file;
using silofill::testing::run_silofill;
using silofill::testing::scratch_dir;

const std::string kSource = SILOFILL_SOURCE_DIR;
const std::string kMono = kSource + "/data/scenes/continuum-mono.toml";

TEST(ContinuumCli, NewtonWritesTheProfilesAndALevelRecord) {
  const auto dir = scratch_dir("continuum-newton");
  const auto r =
      run_silofill("continuum " + kMono + " --set continuum.method=newton --no-plot --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(read_file(dir / "summary.json"));
  EXPECT_TRUE(s["steady"].get<bool>());
  EXPECT_EQ(s["parameters"]["continuum.method"], "newton");
  ASSERT_TRUE(s.contains("newton_levels"));
  EXPECT_EQ(s["newton_levels"].back()["N"], 400);
  EXPECT_LT(s["closed_form_R_max_rel_err"].get<double>(), 1e-9);
  EXPECT_LT(s["conservation_rel_err"].get<double>(), 1e-12);
  const std::string csv = read_file(dir / "profiles.csv");
  EXPECT_NE(csv.find("\nx,h,theta,R,v\n"), std::string::npos);
}

TEST(ContinuumCli, MatrixClosureWritesTheStratigraphy) {
  const auto dir = scratch_dir("continuum-matrix");
  // A short matrix run: 50 cells, to t = 2e4 (the pile reaches the far wall; not yet steady, exit 1).
  const auto r =
      run_silofill("continuum " + kSource +
                   "/data/scenes/continuum-matrix.toml --set continuum.N=50 --set continuum.t_max=2e4 "
                   "--no-plot --out " +
                   dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.err;  // not steady by t_max: said, and the outputs are still written
  const auto s = nlohmann::json::parse(read_file(dir / "summary.json"));
  EXPECT_FALSE(s["steady"].get<bool>());
  EXPECT_LT(s["species_balance_rel_err"].get<double>(), 1e-10);
  const std::string strata = read_file(dir / "stratigraphy.csv");
  EXPECT_NE(strata.find("\nx,z_bottom,z_top,phi_up\n"), std::string::npos);
}

// A run out of its step budget (continuum.max_steps, issue 17) ends with a message naming the budget, in
// one advance (one species) and step by step (the matrix closure); the integrator's own error text goes into
// that message, not raw onto stderr.
TEST(ContinuumCli, StepBudgetEndsTheRunWithAMessage) {
  for (const std::string& scene : {kMono, kSource + "/data/scenes/continuum-matrix.toml"}) {
    const auto dir = scratch_dir("continuum-budget");
    const auto r = run_silofill("continuum " + scene + " --set continuum.N=50 --set continuum.max_steps=20 " +
                                "--no-plot --out " + dir.string());
    EXPECT_EQ(r.exit_code, 1) << scene << "\n" << r.err;
    EXPECT_NE(r.err.find("no steady state within the step budget of 20 time steps"), std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("[CVODE ERROR]"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "summary.json")) << scene;
  }
}

// lambda = 20 at N = 3200 with a step budget of 22: Newton stops on the grids from N = 100 on (a singular
// Jacobian where the rolling speed is cut at 0 near the wall), the pseudo-transient that replaces it needs
// 11-20 steps there but 24 on the finest grid, and the transient after it runs out of its 22 (issue 18 item
// 4). The user gets one line that says which step of the method failed, on which grid, and why; no SUNDIALS
// text of its own.
TEST(ContinuumCli, AFailedNewtonLevelIsOneLineThatNamesTheGrid) {
  const auto dir = scratch_dir("continuum-newton-fails");
  const auto r =
      run_silofill("continuum " + kMono + " --set continuum.method=newton --set theory.lambda=20 " +
                   "--set continuum.N=3200 --set continuum.max_steps=22 --no-plot --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("Newton did not converge on the grid of N = 3200 (KIN_"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nor did the pseudo-transient (no steady state within 22 steps)"), std::string::npos)
      << r.err;
  EXPECT_NE(
      r.err.find("the transient that replaces them failed: no steady state within the step budget of 22"),
      std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.find("[CVODE ERROR]"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("[KINSOL ERROR]"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
}

// No grid gives Newton a start within a budget of 10 steps (the pseudo-transient needs 17 on N = 25): one
// line that names the last grid and both starts' failures.
TEST(ContinuumCli, NewtonWithoutAStartIsOneLine) {
  const auto dir = scratch_dir("continuum-newton-no-start");
  const auto r =
      run_silofill("continuum " + kMono + " --set continuum.method=newton --set continuum.max_steps=10 " +
                   "--no-plot --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no grid gave Newton a start; on the last, N = 400, the pseudo-transient stalled (no "
                       "steady state within 10 steps) and the transient failed: no steady state within the "
                       "step budget of 10"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
}

TEST(ContinuumCli, NewtonRefusesTheNonConservativeFormWithTheKey) {
  const auto dir = scratch_dir("continuum-newton-nc");
  const auto r = run_silofill(
      "continuum " + kMono +
      " --set continuum.method=newton --set continuum.advection=nonconservative --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("continuum.method"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
}

TEST(ContinuumCli, PositivityIsAChoiceRecordedInTheSummary) {
  const auto dir = scratch_dir("continuum-positivity");
  const auto r =
      run_silofill("continuum " + kMono + " --set continuum.N=50 --set continuum.positivity=fluxes " +
                   "--no-plot --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(read_file(dir / "summary.json"));
  EXPECT_EQ(s["parameters"]["continuum.positivity"], "fluxes");
  EXPECT_LT(s["mass_balance_rel_err"].get<double>(), 1e-12);
  const auto bad = run_silofill("continuum " + kMono + " --set continuum.positivity=clip");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("\"constraint\", \"fluxes\""), std::string::npos) << bad.err;
}

TEST(ContinuumCli, UnknownMethodIsABadValue) {
  const auto r = run_silofill("continuum " + kMono + " --set continuum.method=fast");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("continuum.method"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\"transient\", \"newton\""), std::string::npos) << r.err;
}

}  // namespace
