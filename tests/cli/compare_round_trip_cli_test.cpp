// The joint fit's round trip through `silofill compare` (issue 34 item 6): a saved run directory whose
// members.csv holds the continuum's own profiles at known parameters, with Gaussian noise of a known sigma
// per member, is analysed again, and the joint fit (summary.json "joint_fit") must give those parameters
// back within their errors. tests/compare/joint_fit_test.cpp does this for fit_joint alone; here the data
// go the whole way a lattice run's do: members.csv -> combine_members (theta from h by the slope window,
// errors from the members' spread) -> the study's start values -> the fit -> summary.json.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "run_silofill.hpp"
#include "silofill/compare/joint_fit.hpp"

namespace {

using silofill::testing::read_file;
using silofill::testing::run_silofill;
using silofill::testing::scratch_dir;
namespace fs = std::filesystem;
namespace compare = silofill::compare;

// Twenty members. The fit's errors come from the members' spread twice over: the weights 1/sigma^2 of its
// points and the sandwich's covariance. Before the weights' sigma^2 was averaged over neighbouring columns
// (JointFitOptions::smooth_weights), the pulls' standard deviation over 40 seeds of this test was 1.4-2.0
// with 8 members (11 seeds had a parameter beyond 3 errors) and 0.9-1.2 with 20 (2 seeds); with 8 members
// Student's t alone gives 1.18 (joint_fit_test's MembersCovarianceGivesCoverageWithEightMembers). The
// sandwich needs more members than parameters + 1 (its rank is members - 1).
constexpr int kMembers = 20;
constexpr double kL = 60;              // mono-small's silo.L
constexpr int kCellsPerColumn = 2;     // compare::StudyOptions::joint_cells_per_column, the study's default
constexpr std::uint64_t kSeed = 3401;  // issue 34; one fixed seed, so the test is deterministic

// The noise of one member, per column: relative for R and J, absolute for h. About the lattice's own
// member-to-member spread on mono-small (R and J 3-5 %, h 0.1-0.3 lattice constants, so that the windowed
// angle scatters by ~0.02 rad as the lattice's does).
constexpr double kSigmaRelR = 0.04, kSigmaRelJ = 0.04, kSigmaH = 0.2;

// The truth: near what the conservative form's joint fit gives on a real 8-member mono-small run
// (theta_rep 1.045, gamma 0.081, v0 0.368, q 0.828, lambda 0.52), so that the start values the study derives
// from the synthetic profiles (exchange law, v(x), R_t forms, mass balance) lie where they do for the
// lattice.
compare::JointParams truth() {
  compare::JointParams p;
  p.theta_rep = 1.04;
  p.gamma = 0.08;
  p.v0 = 0.37;
  p.q = 0.83;
  p.lambda = 0.52;
  return p;
}

// One CSV file as its header's column positions and its rows of fields.
struct Csv {
  std::map<std::string, std::size_t> index;
  std::vector<std::vector<std::string>> rows;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string s; std::getline(ss, s, ',');) f.push_back(s);
  return f;
}

Csv read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  Csv c;
  std::getline(in, line);
  const std::vector<std::string> names = split(line);
  for (std::size_t i = 0; i < names.size(); ++i) c.index[names[i]] = i;
  while (std::getline(in, line))
    if (!line.empty()) c.rows.push_back(split(line));
  return c;
}

// The feed the analysis fits with, from the members' counters exactly as compare's fed_rate computes it
// (study_joint.cpp): the grains injected during the members' steady windows over those windows' steps.
double fed_rate(const Csv& summary) {
  double injected = 0, steps = 0;
  for (const std::vector<std::string>& r : summary.rows) {
    injected += static_cast<double>(std::stoll(r[summary.index.at("window.injected")]));
    steps += static_cast<double>(std::stoll(r[summary.index.at("window_steps")]));
  }
  return injected / steps;
}

// Standard normal numbers by Box-Muller over mt19937_64: the engine's sequence is fixed by the standard,
// std::normal_distribution's algorithm is not, so the same seed gives the same members on every library.
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1p-53;  // in (0, 1): log(u1) is finite
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1p-53;
    const double r = std::sqrt(-2 * std::log(u1)), phi = 2 * std::numbers::pi * u2;
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }

 private:
  std::mt19937_64 rng_;
  double spare_ = 0;
  bool has_spare_ = false;
};

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// The model's h the way the lattice records it: lattice constants (the lattice's rows x sqrt(3)/2; the
// model's integral of tan theta over columns one lattice constant apart), minus its mean over the columns
// (the co-moving frame). theta is then the lattice's windowed slope of it, as for a real run.
std::vector<double> comoving(const std::vector<double>& h) {
  double mean = 0;
  for (double v : h) mean += v / static_cast<double>(h.size());
  std::vector<double> out;
  for (double v : h) out.push_back(v - mean);
  return out;
}

// members.csv of the template run with h, R and J of every member replaced by the model's plus that
// member's noise; x, F, JF and R_moving stay the lattice's (the joint fit does not read them; the mass
// balance's R_moving only describes the movers).
std::string synthetic_members(const Csv& tmpl, const compare::JointModelProfiles& m) {
  const std::vector<double> h = comoving(m.h);
  Normal z(kSeed);
  const std::vector<std::string> header = {"member", "column", "x", "h", "R", "J", "F", "JF", "R_moving"};
  std::string out;
  for (const std::string& name : header) out += (out.empty() ? "" : ",") + name;
  out += "\n";
  for (std::vector<std::string> r : tmpl.rows) {
    const auto b = static_cast<std::size_t>(std::stoi(r[tmpl.index.at("column")]));
    r[tmpl.index.at("h")] = number(h[b] + kSigmaH * z());
    r[tmpl.index.at("R")] = number(m.R[b] * (1 + kSigmaRelR * z()));
    r[tmpl.index.at("J")] = number(m.J[b] * (1 + kSigmaRelJ * z()));
    std::string line;
    for (const std::string& name : header) line += (line.empty() ? "" : ",") + r[tmpl.index.at(name)];
    out += line + "\n";
  }
  return out;
}

// The real run whose scene, binding and counters the synthetic directory borrows.
class CompareRoundTripCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_dir_ = new fs::path(scratch_dir("round-trip-run"));
    const auto r = run_silofill("run mono-small --members " + std::to_string(kMembers) +
                                " --bootstrap 0 --threads 2 --no-plot --out " + run_dir_->string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*run_dir_);
    delete run_dir_;
  }
  static const fs::path& run_dir() { return *run_dir_; }

 private:
  static fs::path* run_dir_;
};
fs::path* CompareRoundTripCli::run_dir_ = nullptr;

// Every column's centre, x = b + 1/2 (lattice::combine_members).
std::vector<double> column_centres() {
  std::vector<double> x;
  for (int b = 0; b < static_cast<int>(kL); ++b) x.push_back(b + 0.5);
  return x;
}

TEST_F(CompareRoundTripCli, JointFitRecoversTheParametersThatMadeTheMembers) {
  const Csv summary = read_csv(run_dir() / "members-summary.csv");
  ASSERT_EQ(summary.rows.size(), static_cast<std::size_t>(kMembers));
  const double Q_fed = fed_rate(summary);
  const compare::JointParams p = truth();
  const compare::JointModelProfiles m =
      compare::joint_model(compare::VelocityForm::conservative, p, kL, Q_fed, column_centres(),
                           kCellsPerColumn, compare::kJointStartStepBudget);
  for (std::size_t b = 0; b < m.x.size(); ++b)
    ASSERT_TRUE(std::isfinite(m.h[b]) && m.R[b] > 0 && m.J[b] > 0)
        << "the truth has a wall zone at x = " << m.x[b];

  const fs::path dir = scratch_dir("round-trip-synthetic");
  for (const char* f : {"members-summary.csv", "reanalysis.json"}) fs::copy_file(run_dir() / f, dir / f);
  std::ofstream(dir / "members.csv", std::ios::binary)
      << synthetic_members(read_csv(run_dir() / "members.csv"), m);
  const fs::path out = scratch_dir("round-trip-out");
  const auto r =
      run_silofill("compare " + dir.string() + " --out " + out.string() + " --bootstrap 0 --no-plot");
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const nlohmann::json j = nlohmann::json::parse(read_file(out / "summary.json"))["joint_fit"];
  // The model was fed what the analysis feeds it: otherwise q would absorb the difference.
  ASSERT_NEAR(j["Q_fed"].get<double>(), Q_fed, 1e-12 * Q_fed) << j.dump(2);
  const nlohmann::json* conservative = nullptr;
  for (const nlohmann::json& f : j["forms"])
    if (f["model"] == "conservative") conservative = &f;
  ASSERT_NE(conservative, nullptr) << j.dump(2);
  ASSERT_TRUE((*conservative)["ran"].get<bool>()) << conservative->dump(2);
  EXPECT_EQ((*conservative)["status"], "converged") << conservative->dump(2);
  EXPECT_NE((*conservative)["errors_from"].get<std::string>().find("sandwich"), std::string::npos);
  // 3 errors, not 2: one deterministic seed and five parameters, each error estimated from 20 members
  // (Student's t with 19 degrees of freedom, and the small-sample weights above make it 10-15 % too small).
  // Within 2 errors failed a correct fit for 10 of the 40 seeds tried, within 3 for 2 of 40. This seed was
  // fixed before the scans (with 8 members it failed: q at -3.4 errors) and passes with 20. A bias of a few
  // errors (h in rows instead of lattice constants, another feed, a start the fit cannot leave) fails it.
  const std::map<std::string, double> want{
      {"theta_rep", p.theta_rep}, {"gamma", p.gamma}, {"v0", p.v0}, {"q", p.q}, {"lambda", p.lambda}};
  const nlohmann::json& fitted = (*conservative)["parameters"];
  for (const auto& [name, value] : want) {
    ASSERT_TRUE(fitted.contains(name)) << name;
    const double got = fitted[name]["value"].get<double>(), err = fitted[name]["err"].get<double>();
    ASSERT_GT(err, 0) << name;
    EXPECT_LE(std::abs(got - value), 3 * err)
        << name << " = " << got << " +- " << err << ", truth " << value << ": pull " << (got - value) / err;
  }
  // The form that made the data is the AIC-best. Sound to assert: the constant form has no offset
  // lambda/gamma of R, and the paper and minus forms' R_t equation and pinned exchange are other steady
  // states whose J is not q Q x/L. It was the AIC-best in all 80 runs of the seed scans above, by more than
  // 1000 for this seed (on the lattice's own profiles the forms are apart by hundreds).
  EXPECT_EQ(j["best"], "conservative") << j.dump(2);
  fs::remove_all(dir);
  fs::remove_all(out);
}

}  // namespace
