// `silofill lattice` on a mixture as a user runs it: the species columns and counts, segregation in the
// direction the paper finds (more strongly for the larger angle difference), and what it refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "run_silofill.hpp"

namespace {

using silofill::testing::read_file;
using silofill::testing::run_silofill;
using silofill::testing::scratch_dir;
namespace fs = std::filesystem;

const std::string kSource = SILOFILL_SOURCE_DIR;
const std::string kMixtureSmall = kSource + "/data/scenes/mixture-small.toml";
const std::string kMonoSmall = kSource + "/data/scenes/mono-small.toml";

std::string header_line(const std::string& csv) {
  std::stringstream ss(csv);
  for (std::string line; std::getline(ss, line);)
    if (line.rfind("# ", 0) != 0) return line;
  return "";
}

nlohmann::json summary_of(const std::string& arguments, const fs::path& dir) {
  const auto r = run_silofill("lattice " + arguments + " --no-plot --out " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(read_file(dir / "summary.json"));
}

TEST(LatticeMixtureCli, WritesSpeciesColumnsCountsAndTheMajoritySnapshot) {
  const fs::path dir = scratch_dir("mixture");
  const auto r = run_silofill("lattice " + kMixtureSmall + " --members 2 --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_file(dir / "profiles.csv");
  EXPECT_EQ(header_line(csv),
            "x,h,h_err,theta,theta_err,R,R_err,J,J_err,v,v_err,F,F_err,JF,JF_err,R_moving,R_moving_err,R_up,"
            "R_up_err,R_dn,R_dn_err,J_up,J_up_"
            "err,J_dn,"
            "J_dn_err,v_up,v_up_err,v_dn,v_dn_err,phi_up,phi_up_err,phi_dn,phi_dn_err");
  for (const char* key : {"lattice.mu_up = ", "lattice.mu_dn = ", "lattice.mu_up_dn = ", "mixture.Q_up = "})
    EXPECT_NE(csv.find(key), std::string::npos) << key;
  const auto s = nlohmann::json::parse(read_file(dir / "summary.json"));
  for (const char* species : {"up", "dn"}) {
    const std::string a(species);
    EXPECT_GT(s["particles_injected_" + a].get<std::int64_t>(), 0);
    EXPECT_EQ(s["particles_injected_" + a].get<std::int64_t>(),
              s["particles_present_" + a].get<std::int64_t>() + s["particles_lost_" + a].get<std::int64_t>());
  }
  EXPECT_EQ(s["particles_injected_up"].get<std::int64_t>() + s["particles_injected_dn"].get<std::int64_t>(),
            s["particles_injected"].get<std::int64_t>());
  EXPECT_TRUE(s.contains("segregation"));
  EXPECT_TRUE(s.contains("friction_matrix"));
  EXPECT_TRUE(fs::exists(dir / "snapshot.png"));
  EXPECT_TRUE(fs::exists(dir / "profiles.png"));
  fs::remove_all(dir);
}

// The paper: the sticky species gathers near the pour point and Phi_dn rises toward the far wall, more
// strongly for the larger angle difference. mixture-small is the B pair (psi ~ 0.5 rad); the A pair
// (psi ~ 0.15 rad) is the same scene with mu_dn = 0.152. Criteria, each with the standard errors over the
// scene's independent members (a one-sided 4-sigma margin; a false alarm under the null has probability
// below 1e-3 for the t distribution of the member count):
//   - B: rise = Phi_dn(far) - Phi_dn(near) per member, mean > 4 SE;
//   - B: Phi_dn(near) < 1/2 - 4 SE and Phi_dn(far) > 1/2 + 4 SE (the feed is half and half);
//   - A: rise > 4 SE as well, and rise_B - rise_A > 4 sqrt(SE_A^2 + SE_B^2) (independent ensembles).
TEST(LatticeMixtureCli, SegregatesTowardTheFarWallMoreStronglyForTheLargerAngleDifference) {
  const fs::path dir = scratch_dir("segregation");
  const auto b = summary_of(kMixtureSmall, dir)["segregation"];
  const auto a = summary_of(kMixtureSmall + " --set lattice.mu_dn=0.152", dir)["segregation"];
  const double rise_b = b["phi_dn_rise"], err_b = b["phi_dn_rise_err"];
  const double rise_a = a["phi_dn_rise"], err_a = a["phi_dn_rise_err"];
  EXPECT_GT(rise_b, 4 * err_b) << b.dump();
  EXPECT_LT(b["phi_dn_near"].get<double>(), 0.5 - 4 * b["phi_dn_near_err"].get<double>()) << b.dump();
  EXPECT_GT(b["phi_dn_far"].get<double>(), 0.5 + 4 * b["phi_dn_far_err"].get<double>()) << b.dump();
  EXPECT_GT(rise_a, 4 * err_a) << a.dump();
  EXPECT_GT(rise_b - rise_a, 4 * std::hypot(err_a, err_b)) << "A: " << a.dump() << "\nB: " << b.dump();
  fs::remove_all(dir);
}

TEST(LatticeMixtureCli, RejectsInconsistentFrictions) {
  const fs::path dir = scratch_dir("mixture-bad");
  for (const std::string& bad :
       {kMonoSmall + " --set lattice.mu_up=0.2",                        // species friction, one species
        kMixtureSmall + " --set lattice.mu_up=0.05",                    // up must be the stickier one
        kMonoSmall + " --set mixture.Q_up=0.1 --set mixture.Q_dn=0.2 "  // a mixture without mu_up, mu_dn
                     "--set mixture.theta_up_deg=57 --set mixture.theta_dn_deg=48"}) {
    const auto r = run_silofill("lattice " + bad + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("lattice.mu_"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "profiles.csv")) << bad;
  }
  const auto r = run_silofill("calibrate " + kMixtureSmall + " --mu 0.1 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("one species"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
