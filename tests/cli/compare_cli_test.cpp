// `silofill compare DIR` as a user runs it (issue 34 item 5): a finished run's saved members analysed again
// without re-running the lattice gives the run's numbers exactly, other windows give other fits, the saved
// tables read as plain CSV, and bad input is refused with the file and line named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "run_silofill.hpp"

namespace {

using silofill::testing::read_file;
using silofill::testing::run_silofill;
using silofill::testing::scratch_dir;
namespace fs = std::filesystem;

// The run every test re-analyses: mono-small, 3 members, no bootstrap (one species: the joint fit runs).
class CompareCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_dir_ = new fs::path(scratch_dir("compare-run"));
    const auto r = run_silofill(run_command());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static std::string run_command() {
    return "run mono-small --members 3 --bootstrap 0 --threads 2 --out " + run_dir_->string();
  }
  static void TearDownTestSuite() {
    fs::remove_all(*run_dir_);
    delete run_dir_;
  }
  static const fs::path& run_dir() { return *run_dir_; }

 private:
  static fs::path* run_dir_;
};
fs::path* CompareCli::run_dir_ = nullptr;

// summary.json without what names the command, its files and its times.
nlohmann::json fitted_numbers(const fs::path& summary) {
  nlohmann::json s = nlohmann::json::parse(read_file(summary));
  for (const char* key : {"reanalysis_of", "outputs", "timings"}) s.erase(key);
  s["silofill"].erase("command");
  return s;
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file, std::ios::binary) << text; }

// A copy of the run's directory (its saved files only) to spoil.
fs::path copy_of_run(const fs::path& run, const std::string& name) {
  const fs::path dir = scratch_dir(name);
  fs::create_directories(dir);
  for (const char* f : {"members.csv", "members-summary.csv", "reanalysis.json"})
    fs::copy_file(run / f, dir / f);
  return dir;
}

TEST_F(CompareCli, ReanalysisReproducesTheRunExactly) {
  const fs::path out = scratch_dir("compare-same");
  const auto r = run_silofill("compare " + run_dir().string() + " --out " + out.string() + " --bootstrap 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json run = fitted_numbers(run_dir() / "summary.json");
  const nlohmann::json again = fitted_numbers(out / "summary.json");
  EXPECT_EQ(run, again) << nlohmann::json::diff(run, again).dump(2);
  ASSERT_TRUE(run.contains("joint_fit"));
  EXPECT_TRUE(run["joint_fit"].contains("window")) << run["joint_fit"].dump(2);
  const nlohmann::json s = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(s["reanalysis_of"], run_dir().string());
  EXPECT_NE(read_file(out / "report.md").find("Re-analysis of"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "fig3a.png"));
  // The analysis's times in timing.json, as the run's: never in summary.json.
  const nlohmann::json t = nlohmann::json::parse(read_file(out / "timing.json"));
  EXPECT_TRUE(t.contains("joint_fit_seconds") && t.contains("wall_seconds")) << t.dump(2);
  EXPECT_TRUE(t["joint_fit_forms"].contains("conservative")) << t.dump(2);
  EXPECT_FALSE(s.contains("joint_fit_seconds"));
  fs::remove_all(out);
}

TEST_F(CompareCli, AnotherProfileWindowMovesTheJointFitWindow) {
  const fs::path out = scratch_dir("compare-window");
  const auto r = run_silofill("compare " + run_dir().string() + " --out " + out.string() +
                              " --bootstrap 0 --no-plot --profile-window 0.2:0.8");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json run = nlohmann::json::parse(read_file(run_dir() / "summary.json"));
  const nlohmann::json again = nlohmann::json::parse(read_file(out / "summary.json"));
  const double L = 60;
  EXPECT_NEAR(run["joint_fit"]["window"][0].get<double>(), 0.1 * L, 1e-9) << run["joint_fit"].dump(2);
  EXPECT_NEAR(again["joint_fit"]["window"][0].get<double>(), 0.2 * L, 1e-9) << again["joint_fit"].dump(2);
  EXPECT_NEAR(again["joint_fit"]["window"][1].get<double>(), 0.8 * L, 1e-9);
  EXPECT_NE(run["joint_fit"], again["joint_fit"]);
  EXPECT_FALSE(fs::exists(out / "fig3a.png"));
  fs::remove_all(out);
}

TEST_F(CompareCli, OtherVelocityFormsAreFittedOnRequest) {
  const fs::path out = scratch_dir("compare-forms");
  const auto r = run_silofill("compare " + run_dir().string() + " --out " + out.string() +
                              " --bootstrap 0 --no-plot --forms constant,paper");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json again = nlohmann::json::parse(read_file(out / "summary.json"));
  ASSERT_EQ(again["joint_fit"]["forms"].size(), 2u) << again["joint_fit"].dump(2);
  EXPECT_EQ(again["joint_fit"]["forms"][0]["model"], "constant");
  EXPECT_EQ(again["joint_fit"]["forms"][1]["model"], "paper");
  fs::remove_all(out);
  const auto bad =
      run_silofill("compare " + run_dir().string() + " --out " + out.string() + " --forms linear");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--forms linear: 'linear' is not one of them"), std::string::npos) << bad.err;
  const auto badc =
      run_silofill("compare " + run_dir().string() + " --out " + out.string() + " --closures A,C");
  EXPECT_EQ(badc.exit_code, 2);
  EXPECT_NE(badc.err.find("'C' is not one of them"), std::string::npos) << badc.err;
  fs::remove_all(out);
}

// The run records its saved files as its outputs, and the same run again replaces the re-analysis too.
TEST_F(CompareCli, DefaultOutIsTheRunsReanalysisDirectoryAndTheRunReplacesIt) {
  const auto r = run_silofill("compare " + run_dir().string() + " --no-plot --bootstrap 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(run_dir() / "reanalysis" / "summary.json"));
  const std::string record = read_file(run_dir() / ".silofill" / "run.json");
  for (const char* f : {"members.csv", "members-summary.csv", "reanalysis.json"})
    EXPECT_NE(record.find(f), std::string::npos) << record;
  const auto again = run_silofill(run_command());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_FALSE(fs::exists(run_dir() / "reanalysis"));
  // Another command's outputs: compare refuses the run's own directory.
  const auto into_run = run_silofill("compare " + run_dir().string() + " --out " + run_dir().string());
  EXPECT_EQ(into_run.exit_code, 2);
  EXPECT_NE(into_run.err.find("holds the outputs of `silofill run`"), std::string::npos) << into_run.err;
}

TEST_F(CompareCli, MemberTablesStartWithANamedHeader) {
  std::ifstream in(run_dir() / "members.csv");
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, "member,column,x,h,R,J,F,JF,R_moving");
  EXPECT_EQ(row.rfind("0,0,0.5,", 0), 0u) << row;
  std::ifstream summary(run_dir() / "members-summary.csv");
  std::getline(summary, header);
  for (const char* column : {"member", "samples", "window_steps", "steady", "reach_step", "steady_step",
                             "end_step", "window.injected", "counters.moves"})
    EXPECT_NE(header.find(column), std::string::npos) << column;
  const nlohmann::json s = nlohmann::json::parse(read_file(run_dir() / "summary.json"));
  std::string outputs = s["outputs"].dump();
  for (const char* f : {"members.csv", "members-summary.csv", "reanalysis.json"})
    EXPECT_NE(outputs.find(f), std::string::npos) << f;
}

TEST_F(CompareCli, BadInputIsRefusedWithTheFileNamed) {
  const auto none = run_silofill("compare " + scratch_dir("compare-nothing").string() + "/nowhere");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no such directory"), std::string::npos) << none.err;

  const fs::path missing = copy_of_run(run_dir(), "compare-missing");
  fs::remove(missing / "members.csv");
  const auto m = run_silofill("compare " + missing.string() + " --no-plot");
  EXPECT_EQ(m.exit_code, 2);
  EXPECT_NE(m.err.find((missing / "members.csv").string() + ": no such file"), std::string::npos) << m.err;

  const fs::path bad_number = copy_of_run(run_dir(), "compare-bad-number");
  std::string text = read_file(bad_number / "members.csv");
  const std::size_t line3 = text.find('\n', text.find('\n') + 1) + 1;  // the second data row
  text.replace(line3, text.find(',', line3) - line3, "zero");
  write(bad_number / "members.csv", text);
  const auto b = run_silofill("compare " + bad_number.string() + " --no-plot");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find((bad_number / "members.csv").string() + ":3: member 'zero'"), std::string::npos)
      << b.err;

  const fs::path no_column = copy_of_run(run_dir(), "compare-no-column");
  text = read_file(no_column / "members-summary.csv");
  text.replace(text.find("window_steps"), 12, "window_stops");
  write(no_column / "members-summary.csv", text);
  const auto c = run_silofill("compare " + no_column.string() + " --no-plot");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find((no_column / "members-summary.csv").string() + ":1: the header has no column "
                                                                      "'window_steps'"),
            std::string::npos)
      << c.err;

  const fs::path edited = copy_of_run(run_dir(), "compare-edited");
  text = read_file(edited / "reanalysis.json");
  text.replace(text.find("\"seed\": 1"), 9, "\"seed\": 2");
  write(edited / "reanalysis.json", text);
  const auto e = run_silofill("compare " + edited.string() + " --no-plot");
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find((edited / "reanalysis.json").string() + ": the scene rebuilt from it"),
            std::string::npos)
      << e.err;

  const auto w = run_silofill("compare " + run_dir().string() + " --out " +
                              scratch_dir("compare-bad-window").string() + " --profile-window 0.8:0.2");
  EXPECT_EQ(w.exit_code, 2);
  EXPECT_NE(w.err.find("--profile-window 0.8:0.2: expected 0 <= LO < HI <= 1"), std::string::npos) << w.err;
  for (const fs::path& d : {missing, bad_number, no_column, edited}) fs::remove_all(d);
}

}  // namespace
