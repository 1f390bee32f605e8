// `silofill lattice` and `silofill calibrate` as a user runs them.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "run_silofill.hpp"

namespace {

using silofill::testing::read_file;
using silofill::testing::run_silofill;
using silofill::testing::scratch_dir;
namespace fs = std::filesystem;

const std::string kSource = SILOFILL_SOURCE_DIR;
const std::string kSmall = kSource + "/data/scenes/mono-small.toml";

std::string first_data_line(const std::string& csv) {
  std::stringstream ss(csv);
  for (std::string line; std::getline(ss, line);)
    if (line.rfind("# ", 0) != 0) return line;
  return "";
}

TEST(LatticeCli, WritesProfilesSummaryAndSnapshot) {
  const fs::path dir = scratch_dir("lattice");
  const auto r = run_silofill("lattice " + kSmall + " --out " + dir.string() + " --members 2 --seed 7");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_file(dir / "profiles.csv");
  // The default rules (runners) count the grains in free flight apart: the F and JF columns.
  EXPECT_EQ(first_data_line(csv),
            "x,h,h_err,theta,theta_err,R,R_err,J,J_err,v,v_err,F,F_err,JF,JF_err,R_moving,R_moving_err");
  for (const char* key : {"lattice.seed = 7", "lattice.members = 2", "lattice.rules = runners",
                          "lattice.reflection = bounce_back", "lattice.gravity = rotate", "lattice.g = 1",
                          "lattice.erosion = reflect", "lattice.feed = surface"})
    EXPECT_NE(csv.find(key), std::string::npos) << key;
  const std::string json = read_file(dir / "summary.json");
  for (const char* key : {"\"seed\": 7", "\"members\": 2", "\"particles_injected\": 48000",
                          "\"particles_present\": 48000", "\"particles_lost\": 0", "\"theta_rep_deg\"",
                          "\"theta_rep_deg_err\"", "\"steady_window\"", "\"lattice.wall_support\""})
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  // The wall time, the one thing that differs between identical runs, is kept out of summary.json.
  EXPECT_EQ(json.find("\"wall_seconds\""), std::string::npos);
  EXPECT_NE(read_file(dir / "timing.json").find("\"wall_seconds\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "snapshot.png"));
  EXPECT_TRUE(fs::exists(dir / "profiles.png"));
  fs::remove_all(dir);
}

TEST(LatticeCli, ThreadCountGivesByteIdenticalOutputs) {
  const fs::path one = scratch_dir("threads1"), two = scratch_dir("threads2");
  ASSERT_EQ(run_silofill("lattice " + kSmall + " --no-plot --threads 1 --out " + one.string()).exit_code, 0);
  ASSERT_EQ(run_silofill("lattice " + kSmall + " --no-plot --threads 2 --out " + two.string()).exit_code, 0);
  // The recorded command differs only in --out; compare the rows and the parameters.
  auto body = [](const std::string& csv) { return csv.substr(csv.find("\n# scene:")); };
  EXPECT_EQ(body(read_file(one / "profiles.csv")), body(read_file(two / "profiles.csv")));
  auto summary = [](const fs::path& d) {
    std::string s = read_file(d / "summary.json");  // no wall time in it: identical
    return s.substr(s.find("\"seed\""));
  };
  EXPECT_EQ(summary(one), summary(two));
  fs::remove_all(one);
  fs::remove_all(two);
}

// The exchange law theta = theta_rep - K/R beside the window slope (docs/calibration.md, "Is the lattice
// local?"). On a pile that obeys it the slope falls short of theta_rep everywhere (K/R > 0), so the window
// slope is below the law's angle; the fit uses every 5th column of [0.1 L, 0.9 L] = [4, 36].
TEST(LatticeCli, ReportsTheExchangeLawBesideTheWindowSlope) {
  const fs::path dir = scratch_dir("lattice-law");
  const auto r = run_silofill("lattice " + kSource +
                              "/data/scenes/runners.toml --no-plot --members 2 "
                              "--set silo.L=40 --set lattice.particles=40000 --out " +
                              dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("exchange law theta = theta_rep - K/R over [4, 36]: theta_rep = "), std::string::npos)
      << r.out;
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "summary.json"));
  const nlohmann::json& law = j.at("exchange_law");
  ASSERT_TRUE(law.at("fitted").get<bool>()) << law.dump();
  EXPECT_EQ(law.at("points").get<int>(), 7);
  EXPECT_GT(law.at("theta_rep_deg").get<double>(),
            j.at("theta_rep_deg").get<double>() + 3.0 * law.at("theta_rep_deg_err").get<double>());
  EXPECT_LT(law.at("theta_rep_deg").get<double>(), 90.0);
  EXPECT_GT(law.at("gamma").get<double>(), 0.0);
  EXPECT_NEAR(law.at("gamma").get<double>(), 0.3 / 40 / law.at("K").get<double>(), 1e-12);
  // The steady window's events per non-static grain and step, the rates the law's gamma is made of: a
  // contact is a friction stop, a reflection or a forced stop.
  const nlohmann::json& w = j.at("events").at("steady_window");
  const nlohmann::json& t = w.at("totals");
  EXPECT_EQ(t.at("contacts").get<std::int64_t>(), t.at("friction_stops").get<std::int64_t>() +
                                                      t.at("reflections").get<std::int64_t>() +
                                                      t.at("forced_stops").get<std::int64_t>());
  const double grain_steps = w.at("grain_steps").get<double>();
  EXPECT_GT(grain_steps, 0.0);
  for (const char* e : {"contacts", "erosions", "runner_stops", "moves"}) {
    EXPECT_GT(t.at(e).get<std::int64_t>(), 0) << e;
    EXPECT_LT(t.at(e).get<std::int64_t>(), j.at("events").at("totals").at(e).get<std::int64_t>()) << e;
    EXPECT_DOUBLE_EQ(w.at("per_grain_and_step").at(e).get<double>(), t.at(e).get<double>() / grain_steps)
        << e;
  }
  // One member has no standard errors: the law still gets an angle, its errors from the scatter.
  const auto one = run_silofill("lattice " + kSource +
                                "/data/scenes/runners.toml --no-plot --members 1 "
                                "--set silo.L=40 --set lattice.particles=40000 --out " +
                                dir.string() + "-one");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.out.find("errors from the scatter about the law"), std::string::npos) << one.out;
  const nlohmann::json law1 =
      nlohmann::json::parse(read_file(dir.string() + "-one/summary.json")).at("exchange_law");
  ASSERT_TRUE(law1.at("fitted").get<bool>()) << law1.dump();
  EXPECT_GT(law1.at("theta_rep_deg_err").get<double>(), 0.0);
  EXPECT_TRUE(law1.at("chi2_per_dof").is_null());
  fs::remove_all(dir);
  fs::remove_all(dir.string() + "-one");
}

TEST(LatticeCli, RejectsWhatTheLatticeCannotRun) {
  const fs::path dir = scratch_dir("lattice-bad");
  for (const std::string& bad :
       {std::string("--set silo.L=60.5"), std::string("--set silo.Q=1.5"),
        // A feed that never fills the silo would run for ever (issue 17): refused before the start.
        std::string("--set silo.Q=0"), std::string("--set silo.Q=1e-300"),
        std::string("--set silo.Q=1e-6 --set lattice.particles=3000"),
        std::string("--set mixture.Q_up=0.1 --set mixture.Q_dn=0.2 "
                    "--set mixture.theta_up_deg=57 --set mixture.theta_dn_deg=48")}) {
    const auto r = run_silofill("lattice " + kSmall + " " + bad + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_FALSE(r.err.empty());
    if (bad.find("silo.Q=0") != std::string::npos) {
      EXPECT_NE(r.err.find("silo.Q: 0 is out of range (expected Q > 0"), std::string::npos) << r.err;
    } else if (bad.find("e-") != std::string::npos) {
      EXPECT_NE(r.err.find("more than a member can run (expected Q > 0"), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(dir / "profiles.csv")) << bad;
  }
  fs::remove_all(dir);
}

TEST(LatticeCli, CalibrateWritesTheCurve) {
  const fs::path dir = scratch_dir("calibrate");
  const auto r = run_silofill("calibrate " + kSmall +
                              " --mu 0.1,0.3 --members 2 --set lattice.particles=4000 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_file(dir / "calibration.csv");
  EXPECT_EQ(first_data_line(csv),
            "mu,theta_deg_L60,theta_deg_err_L60,theta_law_deg_L60,theta_law_deg_err_L60");
  EXPECT_NE(csv.find("\n0.10000000000000001,"), std::string::npos) << csv;
  EXPECT_TRUE(fs::exists(dir / "calibration.png"));
  for (const std::string bad : {"--mu 1.5", "--sizes 4", "--angle 95", "--psi 0.5", "--mu-up 0.3",
                                "--mu 0.2 --angle 50", "--psi 3 --mu-up 0.2"})
    EXPECT_EQ(run_silofill("calibrate " + kSmall + " " + bad + " --out " + dir.string()).exit_code, 2) << bad;
  fs::remove_all(dir);
}

// Several sizes: one curve per L, their spread; --angle solved on the measured curve (between two points the
// curve is the chord, so the root is the linear interpolation), or a clear line when the curve misses it.
TEST(LatticeCli, CalibrateMeasuresSeveralSizesAndSolvesForAnAngle) {
  const fs::path dir = scratch_dir("calibrate-sizes");
  // The old model, whose small piles at mu = 0.3 do not obey the exchange law: the path that says so.
  const std::string base = "calibrate " + kSmall + " --mu 0.1,0.3 --sizes 24,32 --members 2 " +
                           "--set lattice.rules=old-model --set lattice.particles=12000 --out " +
                           dir.string();
  const auto r = run_silofill(base + " --angle 89");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("spread of theta over L = 24, 32"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("L = 24: no mu for theta = 89.00 deg"), std::string::npos) << r.out;
  const std::string csv = read_file(dir / "calibration.csv");
  EXPECT_EQ(
      first_data_line(csv),
      "mu,theta_deg_L24,theta_deg_err_L24,theta_deg_L32,theta_deg_err_L32,theta_spread_deg,"
      "theta_law_deg_L24,theta_law_deg_err_L24,theta_law_deg_L32,theta_law_deg_err_L32,theta_law_spread_deg");
  // The old model's small pile does not obey the exchange law: it says so instead of solving on it.
  EXPECT_NE(r.out.find("no exchange-law angle (the law does not describe this pile"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("L = 24: not solved (exchange law)"), std::string::npos) << r.out;
  // The verdict on the spread follows the CSV: a mu whose two angles differ by more than 3 combined errors.
  int dependent = 0;
  for (const char* row : {"\n0.10000000000000001,", "\n0.29999999999999999,"}) {
    std::istringstream in(csv.substr(csv.find(row) + std::string(row).size()));
    double t24 = 0, e24 = 0, t32 = 0, e32 = 0;
    char comma = 0;
    in >> t24 >> comma >> e24 >> comma >> t32 >> comma >> e32;
    dependent += std::abs(t24 - t32) > 3.0 * std::sqrt(e24 * e24 + e32 * e32) ? 1 : 0;
  }
  EXPECT_NE(
      r.out.find(dependent == 0 ? std::string("every mu agrees across the sizes within 3 standard errors")
                                : fmt::format("{} of 2 mu values differ between sizes", dependent)),
      std::string::npos)
      << r.out;
  // theta at L = 24 for both mu, from the CSV; then the mu for their mean is the midpoint 0.2.
  std::vector<double> theta;
  for (const std::string& row :
       {std::string("\n0.10000000000000001,"), std::string("\n0.29999999999999999,")}) {
    const std::size_t at = csv.find(row);
    ASSERT_NE(at, std::string::npos) << csv;
    theta.push_back(std::stod(csv.substr(at + row.size())));
  }
  ASSERT_NE(theta[0], theta[1]);
  const double mean = 0.5 * (theta[0] + theta[1]);
  const auto solved = run_silofill(base + fmt::format(" --angle {:.17g}", mean));
  ASSERT_EQ(solved.exit_code, 0) << solved.err;
  EXPECT_NE(solved.out.find(fmt::format("L = 24: theta = {:.2f} deg at mu = 0.2000 +- ", mean)),
            std::string::npos)
      << solved.out;
  fs::remove_all(dir);
}

}  // namespace
