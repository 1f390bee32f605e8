// Every seed input and every input a fuzzer ever broke (tests/fuzz/{corpus,regressions}/TARGET/), run
// through the fuzz bodies in every build, so a fixed crash stays fixed (issue 8).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz_bodies.hpp"
#include "silofill/lattice/member_io.hpp"

namespace {

namespace fs = std::filesystem;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <class Body>
int run_all(const std::string& target, Body body) {
  int n = 0;
  for (const char* set : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(SILOFILL_SOURCE_DIR) / "tests/fuzz" / set / target;
    if (!fs::exists(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (!e.is_regular_file() || e.path().filename() == "README") continue;
      EXPECT_EQ(body(read_bytes(e.path())), "") << e.path();
      ++n;
    }
  }
  return n;
}

TEST(FuzzRegressions, SceneLoader) { EXPECT_GE(run_all("scene_loader", silofill::fuzz::scene_loader), 10); }
TEST(FuzzRegressions, CsvReader) { EXPECT_GE(run_all("csv_reader", silofill::fuzz::csv_reader), 3); }
TEST(FuzzRegressions, ResumeFile) { EXPECT_GE(run_all("resume_file", silofill::fuzz::resume_file), 3); }
TEST(FuzzRegressions, ContinuumCheckpoint) {
  EXPECT_GE(run_all("continuum_checkpoint", silofill::fuzz::continuum_checkpoint), 2);
}
TEST(FuzzRegressions, MemberCheckpoint) {
  EXPECT_GE(run_all("member_checkpoint", silofill::fuzz::member_checkpoint), 2);
  // The seeds are of the current format, so that the fuzzer starts inside the decoder, not at its version
  // check: a change of the format must rewrite them (they were written by encode_members of a 3-member,
  // 30-column mixture ensemble, one of them with member 1 missing).
  const fs::path seeds = fs::path(SILOFILL_SOURCE_DIR) / "tests/fuzz/corpus/member_checkpoint";
  for (const char* seed : {"three-members.bin", "two-of-three.bin"}) {
    const auto members = silofill::lattice::decode_members(read_bytes(seeds / seed), 3, 30);
    EXPECT_TRUE(members[0].has_value() && members[2].has_value()) << seed;
  }
}

TEST(FuzzRegressions, CheckpointDirectory) {
  EXPECT_GE(run_all("checkpoint_directory", silofill::fuzz::checkpoint_directory), 3);
  // The same for the members.bin after the NUL of these seeds (the member seeds above).
  const fs::path seeds = fs::path(SILOFILL_SOURCE_DIR) / "tests/fuzz/corpus/checkpoint_directory";
  for (const char* seed : {"good-three-members", "reproduce-two-of-three"}) {
    const std::string bytes = read_bytes(seeds / seed);
    const auto members = silofill::lattice::decode_members(bytes.substr(bytes.find('\0') + 1), 3, 30);
    EXPECT_TRUE(members[0].has_value() && members[2].has_value()) << seed;
  }
}
TEST(FuzzRegressions, CommandLine) { EXPECT_GE(run_all("command_line", silofill::fuzz::command_line), 5); }

// The bodies do detect a broken promise (a test of the test): a CSV error must name the file.
TEST(FuzzRegressions, BodiesReportWhatTheyCheck) {
  EXPECT_EQ(silofill::fuzz::csv_reader("a,b\n1\n"), "");  // a diagnostic naming fuzz.csv: fine
  EXPECT_EQ(silofill::fuzz::scene_loader(std::string("[silo]\nL = \"x\"\n")), "");
}

}  // namespace
