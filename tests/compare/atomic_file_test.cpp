#include "silofill/compare/atomic_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "silofill/compare/profile_table.hpp"

namespace silofill::compare {
namespace {
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("silofill-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(AtomicFile, WritesAndCreatesDirectories) {
  const fs::path dir = scratch("write");
  write_file_atomically(dir / "a" / "b.txt", "hello\n");
  EXPECT_EQ(slurp(dir / "a" / "b.txt"), "hello\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "a"), fs::directory_iterator{}),
            1);  // no temporary left
  fs::remove_all(dir);
}

TEST(AtomicFile, FailedProducerLeavesTargetUntouched) {
  const fs::path dir = scratch("fail");
  write_file_atomically(dir / "out.csv", "old\n");
  EXPECT_THROW(produce_file_atomically(dir / "out.csv",
                                       [](const fs::path& tmp) {
                                         std::ofstream(tmp) << "half a fi";
                                         throw std::runtime_error("crash midway");
                                       }),
               std::runtime_error);
  EXPECT_EQ(slurp(dir / "out.csv"), "old\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  EXPECT_THROW(produce_file_atomically(dir / "none", [](const fs::path&) {}), OutputError);
  fs::remove_all(dir);
}

TEST(AtomicFile, UnwritableLocationIsAnOutputError) {
  EXPECT_THROW(write_file_atomically("/proc/silofill-cannot-write/x.csv", "x"), OutputError);
}

TEST(ProfileTable, CsvRoundTripsEveryBit) {
  ProfileTable t;
  t.comments = {"silofill test", "L = 200"};
  t.add_column("x", {1e-300, 0.1, 1.0 / 3.0});
  t.add_column("R", {std::nan(""), 2.0 / 3.0, 1e300});
  t.add_text_column("status", {"no_solution", "ok", "ok"});
  const fs::path dir = scratch("csv");
  write_csv(dir / "p.csv", t);
  const std::string text = slurp(dir / "p.csv");
  EXPECT_EQ(text.substr(0, 17), "# silofill test\n#");
  EXPECT_NE(text.find("x,R,status\n"), std::string::npos);
  const ProfileTable back = read_csv(dir / "p.csv");
  ASSERT_EQ(back.rows(), 3u);
  EXPECT_EQ(back.comments, t.comments);
  for (std::size_t r = 0; r < 3; ++r) EXPECT_EQ(back.numeric[0][r], t.numeric[0][r]);
  EXPECT_TRUE(std::isnan(back.numeric[1][0]));
  EXPECT_EQ(back.numeric[1][1], 2.0 / 3.0);
  fs::remove_all(dir);
}

TEST(ProfileTable, RejectsRaggedColumns) {
  ProfileTable t;
  t.add_column("x", {1, 2});
  EXPECT_THROW(t.add_column("y", {1}), std::logic_error);
}

}  // namespace
}  // namespace silofill::compare
