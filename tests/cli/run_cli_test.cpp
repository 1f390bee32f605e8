// `silofill run` as a user runs it: lattice + continuum + comparison into summary.json, report.md and the
// figures (each PNG with its .csv and .gp), the built-in default, and what it refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "run_silofill.hpp"

namespace {

using silofill::testing::read_file;
using silofill::testing::run_silofill;
using silofill::testing::scratch_dir;
namespace fs = std::filesystem;

const std::string kSource = SILOFILL_SOURCE_DIR;

TEST(RunCli, MixtureSceneWritesSummaryReportAndFigures) {
  const fs::path dir = scratch_dir("run-mixture");
  const auto r = run_silofill("run " + kSource + "/data/scenes/mixture-small.toml --members 4 --threads 1 " +
                              "--bootstrap 20 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(read_file(dir / "summary.json"));
  for (const char* key : {"r", "r_err", "r_range", "theta_rep_deg", "gamma", "lambda", "v0", "a",
                          "model_selection", "seed", "parameters", "exchange_law"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_TRUE(s["exchange_law"].contains("fitted")) << s["exchange_law"].dump();
  EXPECT_EQ(s["seed"], 1);
  EXPECT_EQ(s["members"], 4);
  for (const char* form : {"paper", "minus", "conservative"}) EXPECT_TRUE(s["lambda"].contains(form)) << form;
  EXPECT_TRUE(s["model_selection"].contains("velocity_forms"));
  EXPECT_TRUE(s["model_selection"].contains("closures"));
  EXPECT_EQ(s["parameters"]["silo.L"], "60");
  // Segregation on this scene is strong (psi ~ 0.5 rad): r is defined, positive and finite.
  ASSERT_TRUE(s["r"].is_number()) << s.dump(2);
  EXPECT_GT(s["r"].get<double>(), 0.0);
  EXPECT_GT(s["r_err"].get<double>(), 0.0);
  ASSERT_EQ(s["r_range"].size(), 2u);
  EXPECT_LT(s["r_range"][0].get<double>(), s["r_range"][1].get<double>());
  // r(x) constancy over the profile window [6, 54] in 6 segments, with bootstrap errors.
  const nlohmann::json& k = s["r_constancy"];
  ASSERT_EQ(k["segments"].size(), 6u) << k.dump(2);
  EXPECT_DOUBLE_EQ(k["window"][0].get<double>(), 6.0);
  EXPECT_NEAR(k["window"][1].get<double>(), 54.0, 1e-12);
  EXPECT_EQ(k["errors"], "r_err and relative_spread_err: bootstrap over members");
  EXPECT_NE(read_file(dir / "report.md").find("r(x) constancy over x ∈ [6, 54] in 6 segments"),
            std::string::npos);
  for (const char* stem : {"fig3a", "fig3b", "fig4a", "fig4b", "fig5"})
    for (const char* ext : {".png", ".csv", ".gp"})
      EXPECT_GT(fs::file_size(dir / (std::string(stem) + ext)), 0u) << stem << ext;
  EXPECT_TRUE(fs::exists(dir / "fig2a.png"));
  EXPECT_TRUE(fs::exists(dir / "fig2b.png"));
  const std::string report = read_file(dir / "report.md");
  for (const char* text :
       {"Fitted values against the paper", "Model selection", "fig5.png", "| r |", "lattice.seed"})
    EXPECT_NE(report.find(text), std::string::npos) << text;
  EXPECT_NE(r.out.find("r = "), std::string::npos) << r.out;
  fs::remove_all(dir);
}

// The event counts per injected grain: the restitution acts only in mover-mover collisions, so at
// epsilon = 1 none is dissipative, and the totals add up.
TEST(RunCli, EventCountsFollowTheRestitution) {
  const fs::path dir = scratch_dir("run-events");
  for (const char* eps : {"1", "0.25"}) {
    const auto r =
        run_silofill("run " + kSource + "/data/scenes/mixture-small.toml --members 2 --threads 1 " +
                     "--bootstrap 0 --no-plot --set lattice.epsilon=" + eps + " --out " + dir.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json ev = nlohmann::json::parse(read_file(dir / "summary.json"))["events"];
    const nlohmann::json& t = ev["totals"];
    const nlohmann::json& per = ev["per_injected_grain"];
    EXPECT_GE(t["injected"].get<std::int64_t>(), 2 * 8000) << ev.dump(2);  // mixture-small: 8000 per member
    EXPECT_GT(t["elastic"].get<std::int64_t>(), 0) << eps;
    EXPECT_NEAR(per["collisions"].get<double>() * t["injected"].get<double>(),
                t["elastic"].get<double>() + t["dissipative"].get<double>(), 1e-6);
    if (std::string(eps) == "1") {
      EXPECT_EQ(t["dissipative"].get<std::int64_t>(), 0);
      EXPECT_EQ(ev["elastic_fraction"].get<double>(), 1.0);
    } else {
      EXPECT_GT(t["dissipative"].get<std::int64_t>(), t["elastic"].get<std::int64_t>());
    }
  }
  fs::remove_all(dir);
}

TEST(RunCli, MonoSceneHasNoExponentButEveryKey) {
  const fs::path dir = scratch_dir("run-mono");
  const auto r = run_silofill("run " + kSource + "/data/scenes/mono-small.toml --members 3 --threads 1 " +
                              "--bootstrap 10 --no-plot --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(read_file(dir / "summary.json"));
  EXPECT_TRUE(s["r"].is_null());
  EXPECT_TRUE(s["theta_rep_deg"].is_number()) << s.dump(2);
  EXPECT_TRUE(s["model_selection"]["closures"].is_null());
  EXPECT_FALSE(fs::exists(dir / "fig3a.png"));
  EXPECT_TRUE(fs::exists(dir / "report.md"));
  fs::remove_all(dir);
}

TEST(RunCli, SummaryDoesNotDependOnTheThreadCount) {
  const fs::path dir = scratch_dir("run-threads");
  const std::string args = "run " + kSource +
                           "/data/scenes/mono-small.toml --members 3 --bootstrap 10 --no-plot " + "--out " +
                           dir.string();
  ASSERT_EQ(run_silofill(args + " --threads 1").exit_code, 0);
  const std::string first = read_file(dir / "summary.json");
  ASSERT_EQ(run_silofill(args + " --threads 2").exit_code, 0);
  EXPECT_EQ(first, read_file(dir / "summary.json"));
  EXPECT_NE(read_file(dir / "timing.json").find("wall_seconds"), std::string::npos);
  fs::remove_all(dir);
}

// The paper scenes at a toy size (the overrides apply to every scene): three directories and the index.
// Fits that the toy profiles cannot support are notes, not failures.
TEST(RunCli, ReproduceRunsEveryPaperSceneAndWritesTheIndex) {
  const fs::path dir = scratch_dir("reproduce");
  const auto r = run_silofill("reproduce --threads 2 --bootstrap 5 --no-plot --set lattice.particles=4000 " +
                              std::string("--set lattice.members=2 --out ") + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* scene : {"mono", "mixture-A", "mixture-B"}) {
    EXPECT_TRUE(fs::exists(dir / scene / "summary.json")) << scene;
    EXPECT_TRUE(fs::exists(dir / scene / "report.md")) << scene;
  }
  const std::string index = read_file(dir / "report.md");
  EXPECT_NE(index.find("[mixture-B/report.md](mixture-B/report.md)"), std::string::npos) << index;
  const nlohmann::json s = nlohmann::json::parse(read_file(dir / "mono" / "summary.json"));
  EXPECT_TRUE(s["lambda"].contains("paper"));
  EXPECT_EQ(s["parameters"]["lattice.particles"], "4000");
  EXPECT_EQ(s["parameters"]["lattice.members"], "2");  // --set lattice.members is honoured
  fs::remove_all(dir);
}

// Without a member count reproduce runs 100 members per scene (issue 7), the scene files' 20 notwithstanding;
// --members sets another count. Silos a few columns wide keep it to seconds.
TEST(RunCli, ReproduceRunsAHundredMembersPerSceneByDefault) {
  const fs::path dir = scratch_dir("reproduce-members");
  const std::string toy =
      "--threads 2 --bootstrap 0 --no-plot --set silo.L=12 --set lattice.particles=300 --out ";
  const auto r = run_silofill("reproduce " + toy + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* scene : {"mono", "mixture-A", "mixture-B"}) {
    const nlohmann::json s = nlohmann::json::parse(read_file(dir / scene / "summary.json"));
    EXPECT_EQ(s["members"], 100) << scene;
    EXPECT_EQ(s["parameters"]["lattice.members"], "100") << scene;
  }
  const auto three = run_silofill("reproduce --members 3 " + toy + dir.string());
  ASSERT_EQ(three.exit_code, 0) << three.err;
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "mono" / "summary.json"))["members"], 3);
  EXPECT_EQ(run_silofill("reproduce --members 1 " + toy + dir.string()).exit_code, 2);
  fs::remove_all(dir);
}

// --target: rounds of 8, then as predicted from 1/sqrt(n), until r_err <= 0.012; the reported error is the
// last round's, the members grew, the rounds are recorded, and the run is the same on 1 and 2 threads.
TEST(RunCli, TargetGrowsTheEnsembleUntilTheErrorIsReached) {
  const fs::path dir = scratch_dir("run-target");
  // The run default as the old model had it (its r_err of 8 members is about 0.02; the runners rules' is
  // 0.004 already): the rounds are what is tested.
  const std::string args =
      "run --target r_err=0.012 --bootstrap 50 --no-plot --set lattice.rules=old-model --set "
      "lattice.particles=8000 --set lattice.mu_dn=0.073 --out " +
      dir.string();
  const auto one = run_silofill(args + " --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const std::string first = read_file(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(first);
  EXPECT_TRUE(s["target"]["reached"].get<bool>());
  EXPECT_LE(s["r_err"].get<double>(), 0.012);
  const auto& rounds = s["target"]["rounds"];
  ASSERT_GE(rounds.size(), 2u);
  EXPECT_EQ(rounds[0]["members"], 8);
  for (std::size_t k = 1; k < rounds.size(); ++k)
    EXPECT_GT(rounds[k]["members"].get<int>(), rounds[k - 1]["members"].get<int>());
  EXPECT_GT(rounds[rounds.size() - 2]["r_err"].get<double>(), 0.012);  // it stopped at the first success
  EXPECT_EQ(s["members"], rounds.back()["members"]);
  EXPECT_EQ(s["r_err"], rounds.back()["r_err"]);
  EXPECT_EQ(s["parameters"]["lattice.members"], std::to_string(s["members"].get<int>()));
  EXPECT_NE(one.err.find("target reached"), std::string::npos) << one.err;
  ASSERT_EQ(run_silofill(args + " --threads 2").exit_code, 0);
  EXPECT_EQ(first, read_file(dir / "summary.json"));
  fs::remove_all(dir);
}

// plan: a pilot of 8 predicts the targeted run's rounds (from 8, by the 1/sqrt(n) law) and its time into
// DIR/plan.json; the targeted run into the same DIR then says how far the plan was off, and so does the
// next plan. Without --target plan is a usage error.
TEST(RunCli, PlanPredictsTheTargetedRunAndReportsHowFarItWasOff) {
  const fs::path dir = scratch_dir("plan");
  // The run default as the old model had it, as in the test above: cheap members, a pilot error above 0.012.
  const std::string target =
      " --target r_err=0.012 --bootstrap 50 --threads 2 --set lattice.rules=old-model --set "
      "lattice.particles=8000 --set lattice.mu_dn=0.073 --out " +
      dir.string();
  const auto plan = run_silofill("plan" + target);
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const nlohmann::json p = nlohmann::json::parse(read_file(dir / "plan.json"));
  EXPECT_EQ(p["pilot"]["members"], 8);
  const auto& rounds = p["predicted"]["rounds"];
  ASSERT_GE(rounds.size(), 1u);
  EXPECT_EQ(rounds[0], 8);
  EXPECT_EQ(p["predicted"]["members"], rounds.back());
  EXPECT_GT(p["predicted"]["wall_seconds"].get<double>(), 0.0);
  // the pilot's error falls as 1/sqrt(n): the predicted count reaches the target
  const double se = p["pilot"]["errors"]["r_err"].get<double>();
  EXPECT_LE(se * std::sqrt(8.0 / p["predicted"]["members"].get<double>()), 0.012);
  const auto run = run_silofill("run --no-plot" + target);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("the plan predicted"), std::string::npos) << run.out;
  const auto again = run_silofill("plan" + target);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("last time the plan predicted"), std::string::npos) << again.out;
  EXPECT_EQ(run_silofill("plan --out " + dir.string()).exit_code, 2);
  fs::remove_all(dir);
}

TEST(RunCli, BadTargetIsAClearError) {
  const fs::path dir = scratch_dir("run-bad-target");
  for (const char* t : {"r=0.01", "q_err=0.01", "r_err=-1", "r_err=abc"}) {
    const auto r = run_silofill(std::string("run --target ") + t + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << t;
    EXPECT_NE(r.err.find("--target"), std::string::npos) << r.err;
  }
  const auto r = run_silofill("run --target r_err=0.01 --checkpoint-every 1 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  fs::remove_all(dir);
}

TEST(RunCli, BadInputIsAClearErrorWithExitCode2) {
  const fs::path dir = scratch_dir("run-bad");
  auto r = run_silofill("run " + (dir / "missing.toml").string());
  EXPECT_EQ(r.exit_code, 2);
  r = run_silofill("run --bootstrap 1 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--bootstrap"), std::string::npos) << r.err;
  r = run_silofill("run --set silo.L=-3 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("silo.L"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  fs::remove_all(dir);
}

}  // namespace
