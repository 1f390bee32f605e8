// `mpirun -np 2 silofill-mpi run|lattice|sweep` (issue 9): the ranks share the ensemble's members (or the
// sweep's points) and rank 0 writes outputs byte-identical to those of the serial `silofill` with the same
// seed; other commands refuse to run on several ranks. Root in CI: mpirun needs --allow-run-as-root; two
// ranks on any machine: --oversubscribe.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "run_silofill.hpp"

namespace fs = std::filesystem;
using silofill::testing::Invocation;
using silofill::testing::read_file;
using silofill::testing::scratch_dir;

namespace {

Invocation run_command(const std::string& command, const fs::path& base) {
  const std::string out = (base / "stdout").string(), err = (base / "stderr").string();
  const int status = std::system((command + " >" + out + " 2>" + err + " </dev/null").c_str());
  Invocation r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

Invocation mpirun(int ranks, const std::string& arguments, const fs::path& base) {
  return run_command(std::string(SILOFILL_MPIEXEC) + " -np " + std::to_string(ranks) +
                         " --allow-run-as-root --oversubscribe " + SILOFILL_MPI_BINARY + " " + arguments,
                     base);
}

Invocation alone(const std::string& arguments, const fs::path& base) {
  return run_command(std::string(SILOFILL_BINARY) + " " + arguments, base);
}

void expect_same_files(const fs::path& a, const fs::path& b, std::initializer_list<const char*> files) {
  for (const char* f : files) {
    ASSERT_TRUE(fs::exists(a / f)) << a / f;
    EXPECT_EQ(read_file(a / f), read_file(b / f)) << f << " differs between 2 ranks and one process";
  }
}

}  // namespace

// 7 members over 2 ranks (4 and 3, so the split is uneven), 1 thread each, against one process on 2
// threads: every output but the timings is the same byte for byte.
TEST(MpiCli, RunOnTwoRanksEqualsOneProcess) {
  const fs::path base = scratch_dir("mpi-run");
  const std::string args =
      "run --members 7 --bootstrap 20 --no-plot --seed 5 --set silo.L=40 --set "
      "lattice.particles=3000 --out ";
  // The same --out both times: the outputs record it.
  const auto two = mpirun(2, args + (base / "out").string() + " --threads 1", base);
  ASSERT_EQ(two.exit_code, 0) << two.err << two.out;
  EXPECT_NE(two.err.find("MPI rank 0 of 2 runs 4 of 7 members"), std::string::npos) << two.err;
  EXPECT_NE(two.err.find("MPI rank 1 of 2 runs 3 of 7 members"), std::string::npos) << two.err;
  fs::rename(base / "out", base / "ranks");
  const auto one = alone(args + (base / "out").string() + " --threads 2", base);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  expect_same_files(base / "ranks", base / "out", {"summary.json", "report.md"});
  fs::remove_all(base);
}

TEST(MpiCli, LatticeOnThreeRanksEqualsOneProcess) {
  const fs::path base = scratch_dir("mpi-lattice");
  const std::string args = "lattice " + std::string(SILOFILL_SOURCE_DIR) +
                           "/data/scenes/mono-small.toml --set lattice.members=5 --no-plot --out ";
  const auto three = mpirun(3, args + (base / "out").string() + " --threads 1", base);
  ASSERT_EQ(three.exit_code, 0) << three.err << three.out;
  EXPECT_NE(three.err.find("MPI rank 2 of 3 runs 1 of 5 members"), std::string::npos) << three.err;
  fs::rename(base / "out", base / "ranks");
  const auto one = alone(args + (base / "out").string(), base);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  expect_same_files(base / "ranks", base / "out", {"summary.json", "profiles.csv"});
  fs::remove_all(base);
}

// A sweep over 2 ranks, each taking the next free point: every point done once, and the summary and each
// point's summary.json the same as one process's.
TEST(MpiCli, SweepOnTwoRanksEqualsOneProcess) {
  const fs::path base = scratch_dir("mpi-sweep");
  {
    std::ofstream f(base / "toy.toml");
    f << "[sweep]\nscene = \"" << SILOFILL_SOURCE_DIR << "/data/scenes/mixture-small.toml\"\n"
      << "set = [\"silo.L=30\", \"lattice.particles=1500\", \"lattice.members=3\"]\nbootstrap = 0\n"
      << "[[axis]]\nkey = \"lattice.mu_dn\"\nvalues = [0.073, 0.1, 0.152]\n"
      << "[[axis]]\nkey = \"lattice.seed\"\nvalues = [1, 2]\n";
  }
  const std::string args =
      "sweep " + (base / "toy.toml").string() + " --threads 1 --out " + (base / "out").string();
  const auto two = mpirun(2, args, base);
  ASSERT_EQ(two.exit_code, 0) << two.err << two.out;
  EXPECT_EQ(silofill::testing::count_of(two.err, ": done in "), 6) << two.err;
  fs::rename(base / "out", base / "ranks");
  const auto one = alone(args, base);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  expect_same_files(base / "ranks", base / "out",
                    {"summary.csv", "report.md", "p0000/summary.json", "p0005/summary.json"});
  fs::remove_all(base);
}

// An output that cannot be made: every rank reports its points as failed and reaches the final barrier, so
// the job ends (a rank that left early would leave the other waiting for ever; `timeout` turns that into
// exit 124) with a failure and nothing written.
TEST(MpiCli, ASweepThatCannotWriteEndsOnEveryRank) {
  const fs::path base = scratch_dir("mpi-sweep-unwritable");
  {
    std::ofstream f(base / "toy.toml");
    f << "[sweep]\nscene = \"" << SILOFILL_SOURCE_DIR << "/data/scenes/mixture-small.toml\"\n"
      << "set = [\"silo.L=30\", \"lattice.particles=1500\", \"lattice.members=2\"]\nbootstrap = 0\n"
      << "[[axis]]\nkey = \"lattice.seed\"\nvalues = [1, 2, 3]\n";
    std::ofstream(base / "out") << "a file\n";
  }
  const auto two =
      run_command("timeout 120 " + std::string(SILOFILL_MPIEXEC) +
                      " -np 2 --allow-run-as-root --oversubscribe " + SILOFILL_MPI_BINARY + " sweep " +
                      (base / "toy.toml").string() + " --threads 1 --out " + (base / "out").string(),
                  base);
  EXPECT_NE(two.exit_code, 0) << two.err;
  EXPECT_NE(two.exit_code, 124) << "the ranks did not end: " << two.err;
  EXPECT_EQ(silofill::testing::count_of(two.err, "silofill sweep: point "), 3) << two.err;
  EXPECT_EQ(read_file(base / "out"), "a file\n");
  fs::remove_all(base);
}

// A command that cannot share its work refuses, once, with exit 2 and nothing written; so do
// checkpoints across ranks.
TEST(MpiCli, CommandsThatCannotShareRefuseOnSeveralRanks) {
  const fs::path base = scratch_dir("mpi-refuse");
  const auto bench = mpirun(2, "bench lattice --quick --out " + (base / "bench").string(), base);
  EXPECT_EQ(bench.exit_code, 2);
  EXPECT_NE(bench.err.find("only `silofill run` (without --target) and `silofill lattice`"),
            std::string::npos)
      << bench.err;
  EXPECT_FALSE(fs::exists(base / "bench"));
  const auto target = mpirun(2, "run --target r_err=0.1 --out " + (base / "target").string(), base);
  EXPECT_EQ(target.exit_code, 2);
  const auto checkpoint =
      mpirun(2,
             "run --members 4 --checkpoint-every 1 --set silo.L=40 --set lattice.particles=3000 --out " +
                 (base / "checkpoint").string(),
             base);
  EXPECT_EQ(checkpoint.exit_code, 2);
  EXPECT_NE(checkpoint.err.find("not available across 2 MPI processes"), std::string::npos) << checkpoint.err;
  EXPECT_FALSE(fs::exists(base / "checkpoint" / "summary.json"));
  fs::remove_all(base);
}
