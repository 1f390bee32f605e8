// `silofill sweep` (issue 9): a grid of scenes into DIR/pNNNN/ with status files, restartable, with a
// summary CSV, a plot and a report; every bad sweep file a clear error before anything runs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "run_silofill.hpp"

namespace fs = std::filesystem;
using silofill::testing::count_of;
using silofill::testing::read_file;
using silofill::testing::run_silofill;
using silofill::testing::scratch_dir;

namespace {

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// mixture-small at a toy size: 2 x 2 points of a few tenths of a second each. The first axis moves the dn
// species' friction and its angle of repose together.
const std::string kToy = R"(
[sweep]
name = "toy"
description = "mu_dn and epsilon on a toy silo"
scene = ")" + std::string(SILOFILL_SOURCE_DIR) +
                         R"(/data/scenes/mixture-small.toml"
set = ["silo.L=30", "lattice.particles=1500", "lattice.members=4"]
bootstrap = 0

[[axis]]
key = ["lattice.mu_dn", "mixture.theta_dn_deg"]
values = [[0.073, 28.07], [0.152, 47.9]]

[[axis]]
key = "lattice.epsilon"
values = [0.25, 0.5]
)";

}  // namespace

TEST(SweepCli, RunsEveryPointOnceAndRestartsWhereItStopped) {
  const fs::path dir = scratch_dir("sweep");
  write(dir / "toy.toml", kToy);
  const std::string cmd =
      "sweep " + (dir / "toy.toml").string() + " --threads 2 --out " + (dir / "out").string();
  const auto r = run_silofill(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_EQ(count_of(r.err, ": done in "), 4) << r.err;
  for (int p = 0; p < 4; ++p) {
    const fs::path pd = dir / "out" / ("p000" + std::to_string(p));
    EXPECT_EQ(nlohmann::json::parse(read_file(pd / "status.json"))["status"], "done") << pd;
    EXPECT_TRUE(fs::exists(pd / "summary.json")) << pd;
  }
  // The last axis varies fastest; each point's summary records its values.
  const auto p1 = nlohmann::json::parse(read_file(dir / "out" / "p0001" / "summary.json"));
  EXPECT_EQ(p1["parameters"]["lattice.mu_dn"], "0.072999999999999995");
  EXPECT_EQ(p1["parameters"]["lattice.epsilon"], "0.5");
  EXPECT_EQ(p1["parameters"]["silo.L"], "30");
  const auto p3 = nlohmann::json::parse(read_file(dir / "out" / "p0003" / "summary.json"));
  EXPECT_EQ(p3["parameters"]["lattice.mu_dn"], "0.152");
  EXPECT_NEAR(std::stod(p3["parameters"]["mixture.theta_dn"].get<std::string>()), 47.9 * M_PI / 180, 1e-12);
  const std::string csv = read_file(dir / "out" / "summary.csv");
  EXPECT_NE(csv.find("point,lattice.mu_dn,lattice.epsilon,r,r_err"), std::string::npos) << csv;
  EXPECT_EQ(count_of(csv, ",done\n"), 4) << csv;
  EXPECT_TRUE(fs::exists(dir / "out" / "sweep.png"));
  EXPECT_NE(read_file(dir / "out" / "report.md").find("[p0003](p0003/report.md)"), std::string::npos);

  // Again: nothing to run. Without one point's status: that point alone, and the same summary.
  const auto again = run_silofill(cmd);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("4 points, 4 done before, 0 to run"), std::string::npos) << again.out;
  fs::remove(dir / "out" / "p0002" / "status.json");
  const auto rest = run_silofill(cmd);
  ASSERT_EQ(rest.exit_code, 0) << rest.err;
  EXPECT_EQ(count_of(rest.err, ": done in "), 1) << rest.err;
  EXPECT_NE(rest.err.find("point 2 ("), std::string::npos) << rest.err;
  EXPECT_EQ(read_file(dir / "out" / "summary.csv"), csv);
  fs::remove_all(dir);
}

TEST(SweepCli, BadSweepFilesAreClearErrorsAndRunNothing) {
  const fs::path dir = scratch_dir("sweep-bad");
  struct Case {
    std::string text, message;
  } cases[] = {
      {"[sweep]\nname = 1\n[[axis]]\nkey = \"silo.L\"\nvalues = [30]\n",
       "bad.toml:2:8: sweep.name: not a string"},
      {"[sweep]\n", "axis: no axis"},
      {"[[axis]]\nkey = \"silo.L\"\nvalues = []\n", "axis.values: missing or empty"},
      {"[[axis]]\nkey = \"silo.L\"\nvalues = [30, 30]\n", "a value given twice"},
      {"[[axis]]\nkey = \"lattice.mu_dn\"\nvalues = [0.1]\n[[axis]]\nkey = \"lattice.mu_dn\"\nvalues = "
       "[0.2]\n",
       "swept twice"},
      {"[sweep]\nscene = \"nowhere.toml\"\n[[axis]]\nkey = \"silo.L\"\nvalues = [30]\n", "no scene file"},
      {"[sweep]\nfoo = 1\n[[axis]]\nkey = \"silo.L\"\nvalues = [30]\n", "sweep.foo: unknown key"},
      // The scene loader's verdict on a swept value, at the axis's line in the sweep file.
      {"[sweep]\nset = [\"lattice.members=2\"]\n[[axis]]\nkey = \"lattice.mu_dn\"\nvalues = [0.05, 2.0]\n",
       "bad.toml:4:1: lattice.mu_dn"},
      {"[[axis]]\nkey = \"silo.L\"\nvalues = [30.5]\n",
       "silo.L: 30.5 is not a whole number of lattice columns"},
      {"[[axis]]\nkey = [\"lattice.mu_dn\", \"mixture.theta_dn_deg\"]\nvalues = [[0.1]]\n",
       "bad.toml:3:11: axis.values: not an array of 2 values"},
  };
  for (const Case& c : cases) {
    write(dir / "bad.toml", c.text);
    const auto r = run_silofill("sweep " + (dir / "bad.toml").string() + " --out " + (dir / "out").string());
    EXPECT_EQ(r.exit_code, 2) << c.text;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.text << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.text;
  }
  fs::remove_all(dir);
}

TEST(SweepCli, ADirectoryOfAnotherSweepIsRefused) {
  const fs::path dir = scratch_dir("sweep-other");
  write(dir / "a.toml",
        "[sweep]\nset = [\"silo.L=30\", \"lattice.particles=1500\", \"lattice.members=2\"]\nbootstrap = 0\n"
        "[[axis]]\nkey = \"lattice.seed\"\nvalues = [1]\n");
  write(dir / "b.toml",
        "[sweep]\nset = [\"silo.L=30\", \"lattice.particles=1500\", \"lattice.members=2\"]\nbootstrap = 0\n"
        "[[axis]]\nkey = \"lattice.seed\"\nvalues = [2]\n");
  ASSERT_EQ(run_silofill("sweep " + (dir / "a.toml").string() + " --out " + (dir / "out").string()).exit_code,
            0);
  const auto b = run_silofill("sweep " + (dir / "b.toml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("holds another sweep"), std::string::npos) << b.err;
  fs::remove_all(dir);
}
