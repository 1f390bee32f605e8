// One output directory, one run (issue 17 items 8 and 9; silofill/study/output_directory.hpp): what a
// command writes into --out is never mixed with another run's outputs, and a directory that is not
// silofill's is never written into or cleared.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "run_silofill.hpp"

namespace {

namespace fs = std::filesystem;
using silofill::testing::read_file;
using silofill::testing::run_silofill;
using silofill::testing::scratch_dir;

// The run default at L = 30 with the old model's rules: a fraction of a second per command.
const std::string kQuick =
    " --members 2 --threads 2 --set silo.L=30 --set lattice.rules=old-model "
    "--set lattice.particles=1800 --set lattice.mu_dn=0.073 --no-plot";
const std::string kMixture = std::string(SILOFILL_SOURCE_DIR) + "/data/scenes/mixture-small.toml";

TEST(OutputDirectoryCli, AnEmptyPathOrTheRootIsRefused) {
  for (const std::string& out : {std::string("''"), std::string("/"), std::string("/./")}) {
    const auto r = run_silofill("lattice " + kMixture + kQuick + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << out << "\n" << r.err;
    EXPECT_NE(r.err.find("--out: "), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists("/summary.json"));
  EXPECT_FALSE(fs::exists("summary.json"));
}

TEST(OutputDirectoryCli, ADirectoryThatIsNotSilofillsIsNeverWrittenInto) {
  const fs::path dir = scratch_dir("outdir-foreign");
  std::ofstream(dir / "thesis.tex") << "mine\n";
  for (const char* replace : {"", " --replace"}) {
    const auto r = run_silofill("lattice " + kMixture + kQuick + " --out " + dir.string() + replace);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("holds no silofill run"), std::string::npos) << r.err;
  }
  EXPECT_EQ(read_file(dir / "thesis.tex"), "mine\n");
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  fs::remove_all(dir);
}

// `lattice` after `run` into one DIR left run's report.md beside lattice's summary.json.
TEST(OutputDirectoryCli, AnotherCommandsOutputsAreRefusedOrReplacedNeverMixed) {
  const fs::path dir = scratch_dir("outdir-mixed");
  ASSERT_EQ(run_silofill("run " + kMixture + kQuick + " --bootstrap 0 --out " + dir.string()).exit_code, 0);
  ASSERT_TRUE(fs::exists(dir / "report.md"));
  const auto refused = run_silofill("lattice " + kMixture + kQuick + " --out " + dir.string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("holds the outputs of `silofill run`"), std::string::npos) << refused.err;
  EXPECT_TRUE(fs::exists(dir / "report.md"));
  const auto replaced = run_silofill("lattice " + kMixture + kQuick + " --replace --out " + dir.string());
  ASSERT_EQ(replaced.exit_code, 0) << replaced.err;
  EXPECT_FALSE(fs::exists(dir / "report.md"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  fs::remove_all(dir);
}

// A rerun of the same command removes what the first wrote and the second does not: no stale figure.
TEST(OutputDirectoryCli, TheSameCommandAgainLeavesNoStaleOutput) {
  const fs::path dir = scratch_dir("outdir-again");
  std::string with_plot = kQuick.substr(0, kQuick.size() - std::string(" --no-plot").size());
  ASSERT_EQ(run_silofill("lattice " + kMixture + with_plot + " --out " + dir.string()).exit_code, 0);
  ASSERT_TRUE(fs::exists(dir / "profiles.png"));
  ASSERT_EQ(run_silofill("lattice " + kMixture + kQuick + " --out " + dir.string()).exit_code, 0);
  EXPECT_FALSE(fs::exists(dir / "profiles.png"));
  EXPECT_TRUE(fs::exists(dir / "profiles.csv"));
  fs::remove_all(dir);
}

// Two runs into one DIR at once both exited 0 with one's summary beside the other's figures. The first
// holds the lock for its whole life; here the test holds it, as a running silofill would.
TEST(OutputDirectoryCli, ADirectoryInUseByAnotherRunIsRefused) {
  const fs::path dir = scratch_dir("outdir-busy");
  ASSERT_EQ(run_silofill("lattice " + kMixture + kQuick + " --out " + dir.string()).exit_code, 0);
  const int fd = ::open((dir / ".silofill" / "lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string before = read_file(dir / "summary.json");
  const auto r = run_silofill("lattice " + kMixture + kQuick + " --seed 7 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("in use by another silofill run"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(dir / "summary.json"), before);
  ::close(fd);
  EXPECT_EQ(run_silofill("lattice " + kMixture + kQuick + " --seed 7 --out " + dir.string()).exit_code, 0);
  EXPECT_NE(read_file(dir / "summary.json"), before);
  fs::remove_all(dir);
}

}  // namespace
