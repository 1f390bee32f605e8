// Issue 17, "Silently wrong" and "Accepted but should not be": every input a hostile new user tried that
// silofill took without a word is now an error (exit 2, naming the key or option) or a guarded output.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "run_silofill.hpp"

namespace {

namespace fs = std::filesystem;
using silofill::testing::read_file;
using silofill::testing::run_silofill;
using silofill::testing::scratch_dir;

const std::string kSource = SILOFILL_SOURCE_DIR;
const std::string kMono = kSource + "/data/scenes/mono-small.toml";
const std::string kMixture = kSource + "/data/scenes/mixture-small.toml";
const std::string kQuickLattice = " --members 2 --set lattice.particles=2000 --no-plot";

struct Case {
  std::string args, needle;
};

void expect_refused(const Case& c) {
  const auto r = run_silofill(c.args);
  EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
  EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
}

// Items 12, 18: check ran only the schema, so scenes the lattice then refused were "ok".
TEST(HostileInputCli, CheckRunsTheLatticesOwnValidation) {
  for (const Case& c : {
           Case{"check " + kMono + " --set silo.Q=7", "silo.Q: 7 is not a probability per step"},
           Case{"check " + kMixture + " --set mixture.Q_up=0.8 --set mixture.Q_dn=0.5",
                "1.3 is not a probability"},
           Case{"check " + kMixture + " --set lattice.mu_up=0.01", "is less than lattice.mu_dn"},
           Case{"check " + kMono + " --set lattice.mu_up=0.3", "two species in a one-species scene"},
           Case{"check " + kMono + " --set silo.L=60.5", "60.5 is not a whole number of lattice columns"},
           Case{"check " + kMono + " --set silo.L=1e9",
                "1000000000 columns is outside what the lattice runs"},
           Case{"check " + kSource + "/data/scenes/continuum-mono.toml --set silo.L=60.5 --for lattice",
                "not a whole number"},
       })
    expect_refused(c);
  const auto theory_only =
      run_silofill("check " + kSource + "/data/scenes/continuum-mono.toml --set silo.L=60.5");
  EXPECT_EQ(theory_only.exit_code, 0) << theory_only.err;
  EXPECT_NE(theory_only.out.find("theory only"), std::string::npos) << theory_only.out;
}

// Items 11, 13-17.
TEST(HostileInputCli, ValuesThatWereTakenWithoutAWordAreRefused) {
  for (const Case& c : {
           Case{"theory " + kMono + " --set silo.Q=0 --out " + (scratch_dir("q0") / "o").string(),
                "silo.Q: 0"},
           Case{"lattice " + kMono + kQuickLattice + " --seed -1", "'-1' is not a seed"},
           Case{"lattice " + kMono + kQuickLattice + " --set lattice.seed=9007199254740993",
                "9007199254740993 is out of range"},
           Case{"lattice " + kMixture + kQuickLattice + " --set lattice.mu=0.9",
                "lattice.mu: unused by this scene"},
           Case{"lattice " + kMono + kQuickLattice + " --set lattice.mu=abc --set lattice.mu=0.2",
                "given twice on the command line"},
           Case{"rt --Q 0.3 --L 60 --v0 0.9 --lambda 0.1 --gamma 1 --x 1,,2", "'1,,2' has an empty entry"},
           Case{"rt --Q 0.3 --L 60 --v0 0.9 --lambda 0.1 --gamma 1 --x ''", "'' has an empty entry"},
           Case{"rt --Q 0.3 --L 60 --v0 0.9 --lambda -1e300 --gamma 1 --x 1",
                "outside the range the R_t solver is validated for"},
       })
    expect_refused(c);
}

// Item 10: text went raw into the header lines and the report.
TEST(HostileInputCli, HeaderLinesStayLinesAndTheReportShowsTextAsText) {
  const fs::path base = scratch_dir("hostile-text");
  const fs::path out = base / "new\nline";
  // run_silofill's shell is sh: the newline comes from printf.
  const auto r =
      run_silofill("theory " + kMono + " --no-plot --out \"$(printf '" + base.string() + "/new\\nline')\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream csv(read_file(out / "profiles.csv"));
  std::string line;
  while (std::getline(csv, line) && line.rfind("x,", 0) != 0)
    EXPECT_EQ(line.rfind("# ", 0), 0u) << "a header line that is not a comment: " << line;
  EXPECT_NE(read_file(out / "profiles.csv").find("$'"), std::string::npos);
  expect_refused(
      {"theory " + kMono + " --set \"$(printf 'scene.description=\"a\\nb\"')\"", "control character U+000A"});

  const auto run =
      run_silofill("run " + kMixture +
                   " --members 2 --threads 2 --bootstrap 0 --no-plot --set silo.L=30 --set "
                   "lattice.rules=old-model --set lattice.particles=1800 --set lattice.mu_dn=0.073 "
                   "--set 'scene.description=\"<script>alert(1)</script>\"' --out " +
                   (base / "run").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string md = read_file(base / "run" / "report.md");
  // As text in the description line; the command line stays a code span, where Markdown shows it verbatim.
  EXPECT_NE(md.find("\n\n&lt;script&gt;alert(1)&lt;/script&gt;\n\n"), std::string::npos) << md.substr(0, 400);
  EXPECT_EQ(md.find("\n<script>"), std::string::npos);
  fs::remove_all(base);
}

// Item 1: runs that could not end sat at 100 % CPU until killed -9. Without gravity the feed still ends
// (no member is steady, and the warning says so); a frictionless silo whose entry slot stays taken is
// stopped by the progress bound with a message.
TEST(HostileInputCli, ARunThatCannotFinishSaysSoAndEnds) {
  const fs::path dir = scratch_dir("hostile-no-end");
  const auto no_gravity =
      run_silofill("lattice " + kMono + kQuickLattice + " --set lattice.g=0 --out " + (dir / "g0").string());
  EXPECT_EQ(no_gravity.exit_code, 0) << no_gravity.err;
  EXPECT_NE(no_gravity.err.find("never reached the steady state"), std::string::npos) << no_gravity.err;
  const auto frictionless =
      run_silofill("lattice " + kMono + kQuickLattice + " --set lattice.mu=0 --set lattice.mu_wall=0 --out " +
                   (dir / "mu0").string());
  EXPECT_NE(frictionless.exit_code, 0);
  EXPECT_NE(frictionless.err.find("makes no progress"), std::string::npos) << frictionless.err;
  EXPECT_FALSE(fs::exists(dir / "mu0" / "summary.json"));
  fs::remove_all(dir);
}

// Item 18: a figure with an empty panel printed gnuplot-iostream's "pclose returned error".
TEST(HostileInputCli, AFigureWithoutDataSaysSoQuietly) {
  const fs::path dir = scratch_dir("hostile-empty-figure");
  const auto r =
      run_silofill("lattice " + kMono + " --members 2 --set lattice.particles=2000 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("pclose"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("never reached the steady state"), std::string::npos) << r.err;
  EXPECT_GT(fs::file_size(dir / "profiles.png"), 0u);
  fs::remove_all(dir);
}

}  // namespace
