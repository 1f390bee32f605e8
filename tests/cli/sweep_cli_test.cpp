// `silofill sweep` (issue 9): a grid of scenes into DIR/pNNNN/ with status files, restartable, with a
// summary CSV, a plot and a report; every bad sweep file a clear error before anything runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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
using silofill::testing::start_and_stop;

namespace {

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// As summary.csv writes a number.
std::string fmt_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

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
  // Each point's line says how many are left and how long they will take (issue 17 item 5).
  for (const char* left : {"; 3 left, about ", "; 2 left, about ", "; 1 left, about ", "; 0 left, about "})
    EXPECT_EQ(count_of(r.err, left), 1) << left << "\n" << r.err;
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
  EXPECT_NE(csv.find("point,lattice.mu_dn,lattice.epsilon,psi,q_ratio,r,r_err"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",r_spread,r_spread_err,r_constant_p,r_segment_mean,collisions_per_grain,friction_stops_"
                     "per_grain,r_seg0,r_seg0_err,"),
            std::string::npos)
      << csv;
  for (const char* f : {"r.png", "validity.png"}) EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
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
      {"[sweep]\nagainst = \"lattice.epsilon\"\n[[axis]]\nkey = \"silo.L\"\nvalues = [30]\n",
       "bad.toml:2:11: sweep.against: 'lattice.epsilon' is neither an axis key nor derived (expected one of "
       "psi, "
       "q_ratio, silo.L)"},
      {"[sweep]\nagainst = 2\n[[axis]]\nkey = \"silo.L\"\nvalues = [30]\n", "sweep.against: not a string"},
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

// Plotted against a derived quantity: psi moves with the first axis (mu_dn and its angle together), so the
// series are the restitutions; the report fits r against psi for each and maps r(x)'s constancy.
TEST(SweepCli, AgainstPsiMakesOneSeriesPerOtherAxisValue) {
  const fs::path dir = scratch_dir("sweep-psi");
  std::string text = kToy;
  text.replace(text.find("bootstrap = 0"), 13, "bootstrap = 0\nagainst = \"psi\"");
  write(dir / "toy.toml", text);
  const auto r = run_silofill("sweep " + (dir / "toy.toml").string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const std::string md = read_file(dir / "out" / "report.md");
  EXPECT_NE(md.find("## r against psi = theta_up - theta_dn (rad)"), std::string::npos) << md;
  EXPECT_NE(md.find("**lattice.epsilon=0.25** (2 points)"), std::string::npos) << md;
  EXPECT_NE(md.find("**lattice.epsilon=0.5** (2 points)"), std::string::npos) << md;
  EXPECT_NE(md.find("## Is r(x) constant? The validity map"), std::string::npos) << md;
  // psi = theta_up - theta_dn of each point's own scene, in the summary.
  const auto csv = read_file(dir / "out" / "summary.csv");
  const auto p0 = nlohmann::json::parse(read_file(dir / "out" / "p0000" / "summary.json"));
  const double psi = std::stod(p0["parameters"]["mixture.theta_up"].get<std::string>()) - 28.07 * M_PI / 180;
  EXPECT_NE(csv.find(fmt_number(psi)), std::string::npos) << psi << "\n" << csv;
  fs::remove_all(dir);
}

// An axis of strings: plotted against the value's index along it, and said so.
TEST(SweepCli, AnAxisOfStringsIsPlottedAgainstItsValueIndex) {
  const fs::path dir = scratch_dir("sweep-strings");
  write(dir / "s.toml",
        "[sweep]\nscene = \"" + std::string(SILOFILL_SOURCE_DIR) +
            "/data/scenes/mixture-small.toml\"\nset = [\"silo.L=30\", \"lattice.rules=old-model\", "
            "\"lattice.particles=1500\", "
            "\"lattice.members=3\"]\nbootstrap = 0\n[[axis]]\nkey = \"lattice.collisions\"\nvalues = "
            "[\"fhp1\", "
            "\"all\", \"off\"]\n");
  const auto r = run_silofill("sweep " + (dir / "s.toml").string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const std::string md = read_file(dir / "out" / "report.md");
  EXPECT_NE(md.find("## r against lattice.collisions (value index)"), std::string::npos) << md;
  // x = 0 has no power law: the trend table says so, and the closure-A table starts a paragraph of its own.
  EXPECT_NE(md.find("not fitted: needs every x > 0 and y > 0"), std::string::npos) << md;
  EXPECT_NE(md.find(".\n\n| lattice.collisions (value index) | r | closure A"), std::string::npos) << md;
  // Three points at x = 0, 1, 2, in the table of r beside closure A's.
  for (const char* row : {"\n| 0 | ", "\n| 1 | ", "\n| 2 | "})
    EXPECT_NE(md.find(row), std::string::npos) << row << md;
  fs::remove_all(dir);
}

// An output directory that cannot be made (here a regular file is in its place) is refused before any point
// runs, exit 2 (over MPI ranks, where the claim is skipped, every point says so and the exit is 1: a rank
// that left early would hang the rest).
TEST(SweepCli, AnOutputThatCannotBeMadeIsAnErrorNotACrash) {
  const fs::path dir = scratch_dir("sweep-unwritable");
  write(dir / "toy.toml", kToy);
  write(dir / "out", "a file, not a directory\n");
  const auto r = run_silofill("sweep " + (dir / "toy.toml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(count_of(r.err, ": done in "), 0) << r.err;
  EXPECT_NE(r.err.find("exists and is not a directory"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(dir / "out"), "a file, not a directory\n");
  fs::remove_all(dir);
}

// Issue 17 item 5: SIGINT was taken by each point's lattice and the sweep went on to the next point. Now the
// running point is abandoned, no new one starts, and the sweep ends with 130; the points done stay done.
TEST(SweepCli, SigintStopsTheSweepAndKeepsThePointsDone) {
  const fs::path dir = scratch_dir("sweep-sigint");
  write(dir / "two.toml", R"(
[sweep]
name = "two"
description = "a quick point, then one of several seconds"
scene = ")" + std::string(SILOFILL_SOURCE_DIR) +
                              R"(/data/scenes/mixture-small.toml"
set = ["silo.L=30", "lattice.members=4"]
bootstrap = 0

[[axis]]
key = "lattice.particles"
values = [1500, 2000000]
)");
  const fs::path out = dir / "out";
  EXPECT_EQ(start_and_stop({"sweep", (dir / "two.toml").string(), "--threads", "1", "--out", out.string()},
                           out / "p0000" / "status.json", SIGINT),
            130);
  EXPECT_EQ(nlohmann::json::parse(read_file(out / "p0000" / "status.json"))["status"], "done");
  EXPECT_EQ(nlohmann::json::parse(read_file(out / "p0001" / "status.json"))["status"], "interrupted");
  EXPECT_FALSE(fs::exists(out / "summary.csv"));
  fs::remove_all(dir);
}
