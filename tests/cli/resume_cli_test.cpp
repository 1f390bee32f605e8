// Checkpoint, stop and resume of `silofill lattice` (issue 8): SIGINT finishes the running member, writes
// the checkpoint and exits 130 with no output written; `silofill resume` then produces outputs
// byte-identical to an uninterrupted run; kill -9 never leaves a truncated file under its final name.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "run_silofill.hpp"

namespace {

namespace fs = std::filesystem;
using silofill::testing::file_appears;
using silofill::testing::read_file;
using silofill::testing::run_silofill;
using silofill::testing::scratch_dir;
using silofill::testing::start_and_stop;
using silofill::testing::start_silofill;
using silofill::testing::wait_for_exit;

const std::string kSmall = std::string(SILOFILL_SOURCE_DIR) + "/data/scenes/mixture-small.toml";

// mixture-small at L = 40 (its 6.7 L^2 particles: steady piles), 12 members of about 0.1 s each on one
// thread: long enough to be stopped part-way, short enough for the sanitizer build.
const std::vector<std::string> kSmallSilo{"--set", "silo.L=40", "--set", "lattice.particles=10700"};

std::vector<std::string> lattice_args(const fs::path& out) {
  std::vector<std::string> args{"lattice", kSmall,       "--members",          "12", "--threads", "1",
                                "--out",   out.string(), "--checkpoint-every", "1"};
  args.insert(args.end(), kSmallSilo.begin(), kSmallSilo.end());
  return args;
}

TEST(ResumeCli, InterruptedAndResumedEqualsUninterrupted) {
  const fs::path base = scratch_dir("resume");
  const fs::path dir = base / "run", reference = base / "reference";
  // The uninterrupted run, into the same --out (the recorded command must be the same), then set aside.
  ASSERT_EQ(wait_for_exit(start_silofill(lattice_args(dir))), 0);
  EXPECT_FALSE(fs::exists(dir / "checkpoint"));  // a complete run leaves no checkpoint
  fs::rename(dir, reference);

  const pid_t pid = start_silofill(lattice_args(dir));
  ASSERT_TRUE(file_appears(dir / "checkpoint" / "members.bin"));
  kill(pid, SIGINT);
  EXPECT_EQ(wait_for_exit(pid), 130);
  EXPECT_TRUE(fs::exists(dir / "checkpoint" / "resume.json"));
  for (const char* f : {"profiles.csv", "summary.json", "snapshot.png", "profiles.png"})
    EXPECT_FALSE(fs::exists(dir / f)) << f << " written by an interrupted run";

  const auto resumed = run_silofill("resume " + dir.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  for (const char* f : {"profiles.csv", "summary.json", "snapshot.png", "profiles.png"})
    EXPECT_EQ(read_file(dir / f), read_file(reference / f)) << f << " differs after resume";
  EXPECT_FALSE(fs::exists(dir / "checkpoint"));
  fs::remove_all(base);
}

// A relative --out: the resumed run records the command line of the first, so that its outputs equal an
// uninterrupted run's (resume continues in the directory it is given, issue 17 item 7, without rewriting an
// --out that already names it).
TEST(ResumeCli, ARelativeOutResumesWithTheSameCommandLine) {
  const fs::path base = scratch_dir("resume-relative");
  ASSERT_EQ(wait_for_exit(start_silofill(lattice_args("run"), base)), 0);
  fs::rename(base / "run", base / "reference");
  const pid_t pid = start_silofill(lattice_args("run"), base);
  ASSERT_TRUE(file_appears(base / "run" / "checkpoint" / "members.bin"));
  kill(pid, SIGINT);
  ASSERT_EQ(wait_for_exit(pid), 130);
  const auto resumed = run_silofill("resume " + (base / "run").string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(read_file(base / "run" / "profiles.csv"), read_file(base / "reference" / "profiles.csv"));
  fs::remove_all(base);
}

// kill -9 at several moments: whatever exists under a final name is complete (the checkpoint decodes,
// so resume accepts it, and no output exists before the run's end).
TEST(ResumeCli, KillNineNeverLeavesATruncatedFile) {
  const fs::path dir = scratch_dir("kill9") / "run";
  for (int delay_ms : {50, 400, 900}) {
    const pid_t pid = start_silofill(lattice_args(dir));
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(pid, SIGKILL);
    bool signalled = false;
    wait_for_exit(pid, &signalled);
    if (!signalled) continue;  // finished first on a fast machine: nothing to check
    EXPECT_FALSE(fs::exists(dir / "profiles.csv"));
    EXPECT_FALSE(fs::exists(dir / "summary.json"));
  }
  if (fs::exists(dir / "checkpoint" / "resume.json")) {
    const auto resumed = run_silofill("resume " + dir.string());
    EXPECT_EQ(resumed.exit_code, 0) << resumed.err;  // every checkpoint file on disk was complete
    EXPECT_TRUE(fs::exists(dir / "summary.json"));
  }
  fs::remove_all(dir.parent_path());
}

// A continuum scene in segments of 5 samples: run uninterrupted, then stopped after a checkpoint (no
// `absent` output yet), resumed, and `files` compared with the uninterrupted run's.
void expect_continuum_resume(const char* scene, const char* tag, const char* absent,
                             const std::vector<const char*>& files) {
  const fs::path base = scratch_dir(tag);
  const fs::path dir = base / "run", reference = base / "reference";
  const std::vector<std::string> args{"continuum",
                                      std::string(SILOFILL_SOURCE_DIR) + "/data/scenes/" + scene,
                                      "--checkpoint-every",
                                      "5",
                                      "--out",
                                      dir.string()};
  ASSERT_EQ(wait_for_exit(start_silofill(args)), 0);
  fs::rename(dir, reference);
  const int code = start_and_stop(args, dir / "checkpoint" / "continuum.json");
  if (code == 0) GTEST_SKIP() << "the run finished before the signal arrived";
  EXPECT_EQ(code, 130);
  EXPECT_FALSE(fs::exists(dir / absent));
  const auto resumed = run_silofill("resume " + dir.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  for (const char* f : files)
    EXPECT_EQ(read_file(dir / f), read_file(reference / f)) << f << " differs after resume";
  fs::remove_all(base);
}

// The continuum transient (N = 400: about 1 s, long enough to be stopped).
TEST(ResumeCli, ContinuumInterruptedAndResumedEqualsUninterrupted) {
  expect_continuum_resume("continuum-mono.toml", "resume-continuum", "profiles.csv",
                          {"profiles.csv", "approach.csv", "summary.json", "profiles.png"});
}

// The matrix closure: its checkpoint carries the stratigraphy, so the resumed run writes the same profiles
// and the same stratigraphy.csv as the uninterrupted one.
TEST(ResumeCli, MatrixClosureInterruptedAndResumedEqualsUninterrupted) {
  expect_continuum_resume("continuum-matrix.toml", "resume-matrix", "stratigraphy.csv",
                          {"profiles.csv", "approach.csv", "summary.json", "stratigraphy.csv"});
}

// `silofill run` (lattice + comparison + figures) stopped during its ensemble and resumed: every output
// byte-identical to the uninterrupted run's (the wall times aside: timing.json and the continuum-cost
// figure).
TEST(ResumeCli, RunPipelineInterruptedAndResumedEqualsUninterrupted) {
  const fs::path base = scratch_dir("resume-run");
  const fs::path dir = base / "run", reference = base / "reference";
  std::vector<std::string> args{"run",         kSmall, "--members",          "12", "--threads", "1",
                                "--bootstrap", "20",   "--checkpoint-every", "1",  "--out",     dir.string()};
  args.insert(args.end(), kSmallSilo.begin(), kSmallSilo.end());
  ASSERT_EQ(wait_for_exit(start_silofill(args)), 0);
  EXPECT_FALSE(fs::exists(dir / "checkpoint"));
  fs::rename(dir, reference);
  const int code = start_and_stop(args, dir / "checkpoint" / "members.bin");
  if (code == 0) GTEST_SKIP() << "the run finished before the signal arrived";
  EXPECT_EQ(code, 130);
  EXPECT_TRUE(fs::exists(dir / "checkpoint" / "resume.json"));
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "report.md"));
  const auto resumed = run_silofill("resume " + dir.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(reference)) {
    const std::string name = entry.path().filename().string();
    if (name == "timing.json" || name.rfind("continuum-cost.", 0) == 0) continue;  // wall times
    EXPECT_EQ(read_file(dir / name), read_file(entry.path())) << name << " differs after resume";
    ++compared;
  }
  EXPECT_GE(compared, 15);  // summary, report, 7 figures with their csv and gp
  EXPECT_FALSE(fs::exists(dir / "checkpoint"));
  fs::remove_all(base);
}

// `silofill reproduce` stopped in its second scene (mixture-A) and resumed with `silofill resume DIR`: the
// finished scene runs again, the stopped one continues from its checkpoint, and every summary and the
// combined report equal the uninterrupted run's (the paper scenes at L = 40 with 10700 particles, steady
// piles: 5 members of about 0.1 s each leave the signal time to arrive while mixture-A runs).
TEST(ResumeCli, ReproduceInterruptedAndResumedEqualsUninterrupted) {
  const fs::path base = scratch_dir("resume-reproduce");
  const fs::path dir = base / "run", reference = base / "reference";
  const std::vector<std::string> args{"reproduce",
                                      "--set",
                                      "silo.L=40",
                                      "--set",
                                      "lattice.particles=10700",
                                      "--set",
                                      "lattice.members=5",
                                      "--threads",
                                      "1",
                                      "--bootstrap",
                                      "0",
                                      "--no-plot",
                                      "--checkpoint-every",
                                      "1",
                                      "--out",
                                      dir.string()};
  ASSERT_EQ(wait_for_exit(start_silofill(args)), 0);
  EXPECT_FALSE(fs::exists(dir / "checkpoint"));
  fs::rename(dir, reference);
  const int code = start_and_stop(args, dir / "mixture-A" / "checkpoint" / "members.bin");
  if (code == 0) GTEST_SKIP() << "the run finished before the signal arrived";
  EXPECT_EQ(code, 130);
  EXPECT_TRUE(fs::exists(dir / "checkpoint" / "resume.json"));
  EXPECT_FALSE(fs::exists(dir / "report.md"));
  const auto resumed = run_silofill("resume " + dir.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(read_file(dir / "report.md"), read_file(reference / "report.md"));
  for (const char* scene : {"mono", "mixture-A", "mixture-B"})
    for (const char* f : {"summary.json", "report.md"})
      EXPECT_EQ(read_file(dir / scene / f), read_file(reference / scene / f)) << scene << "/" << f;
  EXPECT_FALSE(fs::exists(dir / "checkpoint"));
  EXPECT_FALSE(fs::exists(dir / "mixture-A" / "checkpoint"));
  fs::remove_all(base);
}

// A checkpoint is bound to the run that wrote it (issue 17 items 3 and 6): resume.json edited to another
// seed or friction, or another scene's members.bin put beside it, is refused with exit 2 and the
// checkpoint left as it was; the unedited checkpoint then resumes.
TEST(ResumeCli, ACheckpointResumesOnlyTheRunThatWroteIt) {
  const fs::path base = scratch_dir("resume-bound");
  const fs::path dir = base / "run", other = base / "other";
  ASSERT_EQ(start_and_stop(lattice_args(dir), dir / "checkpoint" / "members.bin", SIGINT), 130);
  const fs::path resume_json = dir / "checkpoint" / "resume.json";
  const std::string original = read_file(resume_json),
                    members = read_file(dir / "checkpoint" / "members.bin");
  for (const char* edit : {"--seed", "--set"}) {
    nlohmann::json j = nlohmann::json::parse(original);
    j["args"].push_back(edit);
    j["args"].push_back(std::string(edit) == "--seed" ? "5" : "lattice.mu_up=0.3");
    std::ofstream(resume_json) << j.dump();
    const auto r = run_silofill("resume " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << edit << "\n" << r.err;
    EXPECT_NE(r.err.find("written by another run"), std::string::npos) << r.err;
    EXPECT_EQ(read_file(dir / "checkpoint" / "members.bin"), members);
  }
  std::ofstream(resume_json) << original;
  // Another scene's members of the same count and width (mono-small at the same L and members).
  std::vector<std::string> mono = lattice_args(other);
  mono[1] = std::string(SILOFILL_SOURCE_DIR) + "/data/scenes/mono-small.toml";
  ASSERT_EQ(start_and_stop(mono, other / "checkpoint" / "members.bin", SIGINT), 130);
  fs::copy_file(other / "checkpoint" / "members.bin", dir / "checkpoint" / "members.bin",
                fs::copy_options::overwrite_existing);
  const auto foreign = run_silofill("resume " + dir.string());
  EXPECT_EQ(foreign.exit_code, 2) << foreign.err;
  EXPECT_NE(foreign.err.find("written by another run"), std::string::npos) << foreign.err;
  std::ofstream(dir / "checkpoint" / "members.bin", std::ios::binary) << members;
  EXPECT_EQ(run_silofill("resume " + dir.string()).exit_code, 0);
  fs::remove_all(base);
}

// Issue 17 item 7: resume of a copied checkpoint wrote into (and over) the original --out.
TEST(ResumeCli, ACopiedCheckpointResumesIntoTheCopy) {
  const fs::path base = scratch_dir("resume-copy");
  const fs::path original = base / "run", copy = base / "copy", bare = base / "bare";
  ASSERT_EQ(start_and_stop(lattice_args(original), original / "checkpoint" / "members.bin", SIGINT), 130);
  const std::string members = read_file(original / "checkpoint" / "members.bin");
  fs::copy(original, copy, fs::copy_options::recursive);
  fs::create_directories(bare);
  fs::copy(original / "checkpoint", bare / "checkpoint", fs::copy_options::recursive);
  for (const fs::path& d : {copy, bare}) {
    const auto r = run_silofill("resume " + d.string());
    ASSERT_EQ(r.exit_code, 0) << d << "\n" << r.err;
    EXPECT_TRUE(fs::exists(d / "profiles.csv")) << d;
  }
  EXPECT_FALSE(fs::exists(original / "profiles.csv"));
  EXPECT_EQ(read_file(original / "checkpoint" / "members.bin"), members);
  EXPECT_EQ(read_file(copy / "profiles.csv").substr(read_file(copy / "profiles.csv").find("\n# scene")),
            read_file(bare / "profiles.csv").substr(read_file(bare / "profiles.csv").find("\n# scene")));
  fs::remove_all(base);
}

TEST(ResumeCli, NothingToResumeIsABadInput) {
  const fs::path dir = scratch_dir("resume-none");
  const auto r = run_silofill("resume " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no checkpoint"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
