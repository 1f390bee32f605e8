// `silofill bench lattice` (issue 7): error against time for ensemble size and run length, and the
// systematic shifts the 1/sqrt(t) law runs into.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "run_silofill.hpp"

namespace fs = std::filesystem;
using silofill::testing::count_of;
using silofill::testing::read_file;
using silofill::testing::run_silofill;
using silofill::testing::scratch_dir;

namespace {

// The run default (mixture-small) at two thirds of its width, with the old model's rules, whose piles are
// steady from 2 L^2 particles on (the runners rules need 6 L^2): seconds.
const std::string kSmall =
    " --set silo.L=40 --set lattice.rules=old-model --set lattice.particles=3000 --bootstrap 20 --threads 2";

}  // namespace

TEST(BenchLatticeCli, WritesTheCurvesTheLawsAndTheSystematicShifts) {
  const fs::path dir = scratch_dir("bench-lattice");
  const auto r = run_silofill("bench lattice --quick" + kSmall + " --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  for (const char* f : {"bench-lattice.csv", "systematics.csv", "bench-lattice.png", "bench-lattice.json"})
    EXPECT_GT(fs::file_size(dir / f), 0u) << f;

  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "bench-lattice.json"));
  EXPECT_EQ(j["scene"]["seed"], 1);
  EXPECT_EQ(j["parameters"]["lattice.steady_after"], "2");
  for (const char* q : {"r", "theta_rep_deg", "v0"}) {
    const auto& law = j["quantities"][q]["ensemble_size_law"];
    EXPECT_EQ(law["points"], 3) << q;  // 4, 8 and 16 members
    EXPECT_TRUE(law["coefficient"].is_number()) << q;
    const auto& sys = j["quantities"][q]["systematics"];
    ASSERT_EQ(sys.size(), 3u) << q;
    EXPECT_EQ(sys[0]["name"], "finite L");
    EXPECT_EQ(sys[0]["set"][0], "silo.L=80");
    EXPECT_EQ(sys[0]["set"][1], "lattice.particles=12000");
    EXPECT_EQ(sys[1]["set"][0], "lattice.steady_after=4");
    EXPECT_EQ(sys[2]["set"][0], "lattice.collisions=all");
    for (const auto& s : sys) {
      if (s["takeover_seconds"].is_number()) {
        EXPECT_GT(s["takeover_seconds"].get<double>(), 0.0);
      }
    }
  }

  // Every point is a row: 3 ensemble sizes, 2 run lengths, 3 variants; the provenance comes first.
  const std::string csv = read_file(dir / "bench-lattice.csv");
  EXPECT_NE(csv.find("lattice.seed = 1"), std::string::npos);
  EXPECT_EQ(count_of(csv, ",members\n"), 3) << csv;
  EXPECT_EQ(count_of(csv, ",length\n"), 2) << csv;
  EXPECT_EQ(count_of(csv, ",finite L\n"), 1) << csv;
  EXPECT_EQ(count_of(read_file(dir / "systematics.csv"), ",transient,"), 3);
  fs::remove_all(dir);
}

// --quick makes the counts the user did not give smaller; the ones given stay (issue 19 item 6).
TEST(BenchLatticeCli, QuickKeepsTheMemberCountsTheUserGave) {
  const fs::path dir = scratch_dir("bench-lattice-counts");
  const auto r = run_silofill("bench lattice --quick --max-members 8 --systematic-members 2" + kSmall +
                              " --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "bench-lattice.json"));
  EXPECT_EQ(j["quantities"]["v0"]["ensemble_size_law"]["points"], 2);  // 4 and 8 members, not up to 16
  const std::string csv = read_file(dir / "bench-lattice.csv");
  EXPECT_EQ(count_of(csv, ",members\n"), 2) << csv;
  EXPECT_EQ(count_of(csv, ",length\n"), 2) << csv;  // --quick's run lengths 1 and 2 x
  fs::remove_all(dir);
}

TEST(BenchLatticeCli, BadInputIsAClearErrorAndWritesNothing) {
  const fs::path dir = scratch_dir("bench-lattice-bad");
  struct Case {
    std::string args, message;
  } cases[] = {
      {"--systematic nocolon", "expected NAME:table.key=value"},
      {"--systematic 'wide:'", "expected NAME:table.key=value"},
      {"--systematic 'odd:lattice.no_such_key=1'", "no_such_key"},
      {"--systematic 'half:silo.L=40.5'", "the systematic 'half'"},
      {"--max-members 1", "--max-members 1: expected at least 2"},
  };
  for (const Case& c : cases) {
    const auto r = run_silofill("bench lattice --quick " + c.args + kSmall + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "bench-lattice.json")) << c.args;
  }
  fs::remove_all(dir);
}
