// Scene loading: defaults, and one test per kind of problem, each pinning the reported position and key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "silofill/scene/scene.hpp"

namespace {

using silofill::scene::Diagnostic;
using silofill::scene::load_scene_file;
using silofill::scene::load_scene_text;
using silofill::scene::LoadResult;

const std::filesystem::path kData = std::filesystem::path(SILOFILL_SOURCE_DIR) / "tests/app/data";

std::string dump(const LoadResult& r) {
  std::string out;
  for (const auto& d : r.problems) out += d.format() + "\n";
  return out.empty() ? "(no problems)\n" : out;
}

LoadResult load(std::string_view text) { return load_scene_text(text, "t.toml"); }

// The one diagnostic reported for `key`; a test fails when there is none or more than one.
Diagnostic problem_for(const LoadResult& r, std::string_view key) {
  std::vector<Diagnostic> hits;
  for (const auto& d : r.problems)
    if (d.key == key) hits.push_back(d);
  EXPECT_EQ(hits.size(), 1u) << "diagnostics for " << key << " in:\n" << dump(r);
  if (hits.empty()) return {"<none>", 0, 0, std::string(key), "<no diagnostic>", ""};
  return hits.front();
}

constexpr std::string_view kSilo = "[silo]\nL = 200.0\nQ = 0.3\n";

TEST(scene_loader, ValidFileResolvesDefaults) {
  auto r = load_scene_text(std::string(kSilo) + "[theory]\ntheta_rep_deg = 57\n", "runs/my-scene.toml");
  ASSERT_TRUE(r.scene) << dump(r);
  EXPECT_TRUE(r.problems.empty());
  const auto& s = *r.scene;
  EXPECT_EQ(s.name, "my-scene");  // the file stem
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.source, "runs/my-scene.toml");
  EXPECT_FALSE(s.is_mixture());
  EXPECT_EQ(s.theory.L, 200.0);
  EXPECT_EQ(s.theory.Q, 0.3);
  EXPECT_EQ(s.theory.v0, 0.9);
  EXPECT_EQ(s.theory.gamma, 1.0);
  EXPECT_NEAR(s.theory.theta_rep, 0.99483767363676778, 1e-15);
  EXPECT_EQ(s.theory.lambda, 0.0);
  EXPECT_EQ(s.theory.rt_form, silofill::continuum::RtForm::paper);
  EXPECT_EQ(s.theory.flow, silofill::continuum::FlowModel::thin);
  EXPECT_TRUE(std::isnan(s.theory.theta_n));  // "not given"
  EXPECT_EQ(s.theory.slope, silofill::continuum::SlopeModel::linear);
  EXPECT_EQ(s.theory.x_min, 1.0);
  EXPECT_EQ(s.theory.points, 200);
  EXPECT_EQ(s.lattice.epsilon, 0.25);
  EXPECT_EQ(s.lattice.mu, 0.25);
}

TEST(scene_loader, DefaultAngleOfReposeIsFiftySevenDegrees) {
  auto r = load(kSilo);
  ASSERT_TRUE(r.scene) << dump(r);
  EXPECT_EQ(r.scene->theory.theta_rep, 0.99483767363676778);
}

TEST(scene_loader, EveryKeyIsRead) {
  auto r = load(
      "[scene]\nname = \"n\"\ndescription = \"d\"\n[silo]\nL = 300\nQ = 0.4\n"
      "[theory]\nv0 = 0.8\ngamma = 2\ntheta_rep = 0.9\nlambda = -0.2\nrt_form = \"conservative\"\n"
      "flow = \"thin\"\nslope = \"tan\"\nx_min = 2.5\npoints = 17\n"
      "[lattice]\nepsilon = 0\nmu = 1\n");
  ASSERT_TRUE(r.scene) << dump(r);
  const auto& s = *r.scene;
  EXPECT_EQ(s.name, "n");
  EXPECT_EQ(s.description, "d");
  EXPECT_EQ(s.theory.L, 300.0);  // an integer is accepted for a float
  EXPECT_EQ(s.theory.Q, 0.4);
  EXPECT_EQ(s.theory.v0, 0.8);
  EXPECT_EQ(s.theory.gamma, 2.0);
  EXPECT_EQ(s.theory.theta_rep, 0.9);
  EXPECT_EQ(s.theory.lambda, -0.2);
  EXPECT_EQ(s.theory.rt_form, silofill::continuum::RtForm::conservative);
  EXPECT_EQ(s.theory.slope, silofill::continuum::SlopeModel::tangent);
  EXPECT_EQ(s.theory.x_min, 2.5);
  EXPECT_EQ(s.theory.points, 17);
  EXPECT_EQ(s.lattice.epsilon, 0.0);
  EXPECT_EQ(s.lattice.mu, 1.0);
}

TEST(scene_loader, MixtureResolvesTotalFeedAndAutomaticExponent) {
  auto r = load("[silo]\nL = 200\n[mixture]\nQ_up = 0.1\nQ_dn = 0.2\ntheta_up_deg = 50\ntheta_dn = 0.5\n");
  ASSERT_TRUE(r.scene) << dump(r);
  ASSERT_TRUE(r.scene->is_mixture());
  const auto& m = *r.scene->theory.mixture;
  EXPECT_EQ(r.scene->theory.Q, 0.1 + 0.2);
  EXPECT_EQ(m.Q_up, 0.1);
  EXPECT_EQ(m.Q_dn, 0.2);
  EXPECT_NEAR(m.theta_up, 50 * std::numbers::pi / 180, 1e-15);
  EXPECT_EQ(m.theta_dn, 0.5);
  EXPECT_FALSE(m.r.has_value());
}

TEST(scene_loader, UnknownKeySuggestsTheNearestKey) {
  auto r = load("[silo]\nL = 200\nLx = 3\nQ = 0.3\n");
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].format(),
            "t.toml:3:1: silo.Lx: unknown key 'Lx' (expected one of: L, Q; did you mean 'L'?)");
}

TEST(scene_loader, UnknownKeyFarFromEveryKeyGetsNoSuggestion) {
  auto d = problem_for(load(std::string(kSilo) + "[lattice]\n  temperature = 3\n"), "lattice.temperature");
  EXPECT_EQ(d.line, 5);
  EXPECT_EQ(d.column, 3);
  EXPECT_EQ(d.expected.rfind("one of: rules, epsilon, mu, mu_wall, g, g_rest, g_loose, gravity,", 0), 0u)
      << d.expected;
  EXPECT_EQ(d.expected.find("did you mean"), std::string::npos) << d.expected;
}

TEST(scene_loader, UnknownTableAtItsHeader) {
  auto d = problem_for(load(std::string(kSilo) + "\n[theroy]\nv0 = 1\n"), "theroy");
  EXPECT_EQ(d.line, 5);
  EXPECT_EQ(d.column, 1);
  EXPECT_EQ(d.message, "unknown table 'theroy'");
  EXPECT_NE(d.expected.find("did you mean 'theory'?"), std::string::npos) << d.format();
}

TEST(scene_loader, KeyOutsideAnyTableNamesItsTable) {
  auto d = problem_for(load("gamma = 1\n[silo]\nL = 200\nQ = 0.3\n"), "gamma");
  EXPECT_EQ(d.line, 1);
  EXPECT_EQ(d.column, 1);
  EXPECT_NE(d.expected.find("did you mean gamma under [theory]?"), std::string::npos) << d.format();
}

TEST(scene_loader, TableNameUsedAsAKeyPointsAtTheTable) {
  // After [silo] every key belongs to silo, so a forgotten [lattice] header makes lattice a key of silo.
  auto d = problem_for(load(std::string(kSilo) + "lattice = 0.25\n"), "silo.lattice");
  EXPECT_EQ(d.line, 4);
  EXPECT_EQ(d.expected, "one of: L, Q; did you mean a [lattice] table?");
}

TEST(scene_loader, StringWhereFloatExpected) {
  auto r = load("[silo]\nL = \"200\"\nQ = 0.3\n");
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].format(),
            "t.toml:2:5: silo.L: wrong type, got a string \"200\" (expected a float)");
}

TEST(scene_loader, FloatWhereIntegerExpected) {
  auto d = problem_for(load(std::string(kSilo) + "[theory]\npoints = 200.5\n"), "theory.points");
  EXPECT_EQ(d.line, 5);
  EXPECT_EQ(d.column, 10);
  EXPECT_EQ(d.message, "wrong type, got a float (200.5)");
  EXPECT_EQ(d.expected, "an integer");
}

TEST(scene_loader, ArrayOrTableWhereScalarExpected) {
  auto r = load("[silo]\nL = [200]\nQ = {value = 0.3}\n[lattice.mu]\nx = 1\n");
  ASSERT_EQ(r.problems.size(), 3u) << dump(r);
  EXPECT_EQ(r.problems[0].key, "silo.L");
  EXPECT_EQ(r.problems[0].line, 2);
  EXPECT_EQ(r.problems[0].message, "wrong type, got an array");
  EXPECT_EQ(r.problems[1].key, "silo.Q");
  EXPECT_EQ(r.problems[1].line, 3);
  EXPECT_EQ(r.problems[1].message, "wrong type, got a table");
  EXPECT_EQ(r.problems[2].key, "lattice.mu");
  EXPECT_EQ(r.problems[2].line, 4);
}

TEST(scene_loader, ScalarWhereTableExpected) {
  auto d = problem_for(load("lattice = 0.25\n" + std::string(kSilo)), "lattice");
  EXPECT_EQ(d.line, 1);
  EXPECT_EQ(d.column, 11);
  EXPECT_EQ(d.message, "wrong type, got a float (0.25)");
  EXPECT_EQ(d.expected, "a table [lattice]");
}

TEST(scene_loader, OutOfRange) {
  auto r = load("[silo]\nL = -1\nQ = 0.3\n");
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].format(), "t.toml:2:5: silo.L: -1 is out of range (expected L > 0)");
}

TEST(scene_loader, IntegerOutOfRange) {
  auto d = problem_for(load(std::string(kSilo) + "[theory]\npoints = 1\n"), "theory.points");
  EXPECT_EQ(d.line, 5);
  EXPECT_EQ(d.message, "1 is out of range");
  EXPECT_EQ(d.expected, "2 <= points <= 10000000");
}

TEST(scene_loader, ProbabilityOutsideUnitInterval) {
  auto d = problem_for(load(std::string(kSilo) + "[lattice]\nepsilon = 0.25\nmu = 1.5\n"), "lattice.mu");
  EXPECT_EQ(d.line, 6);
  EXPECT_EQ(d.column, 6);
  EXPECT_EQ(d.format(),
            "t.toml:6:6: lattice.mu: 1.5 is not a probability (expected a probability, 0 <= mu <= 1)");
}

TEST(scene_loader, NegativeFlux) {
  auto d = problem_for(load("[silo]\nL = 200\nQ = -0.1\n"), "silo.Q");
  EXPECT_EQ(d.line, 3);
  EXPECT_EQ(d.column, 5);
  EXPECT_EQ(d.message, "-0.1 is a negative flux");
  EXPECT_EQ(d.expected, "Q > 0, in particles per update step");
}

TEST(scene_loader, AngleOutOfRangeInTheUnitWritten) {
  auto deg = problem_for(load(std::string(kSilo) + "[theory]\ntheta_rep_deg = 90\n"), "theory.theta_rep_deg");
  EXPECT_EQ(deg.line, 5);
  EXPECT_EQ(deg.format(),
            "t.toml:5:17: theory.theta_rep_deg: 90 is out of range (expected -90 < theta_rep_deg < 90)");
  auto rad = problem_for(load(std::string(kSilo) + "[theory]\ntheta_rep = -1.6\n"), "theory.theta_rep");
  EXPECT_EQ(rad.expected, "-pi/2 < theta_rep < pi/2");
}

TEST(scene_loader, BadEnumValueListsTheAllowedValues) {
  auto d = problem_for(load(std::string(kSilo) + "[theory]\nrt_form = \"plus\"\n"), "theory.rt_form");
  EXPECT_EQ(d.line, 5);
  EXPECT_EQ(d.column, 11);
  EXPECT_EQ(d.message, "'plus' is not a valid rt_form");
  EXPECT_EQ(d.expected, "one of: \"paper\", \"minus\", \"conservative\"");
}

TEST(scene_loader, TangentSpelledTanAndTyposSuggested) {
  auto d = problem_for(load(std::string(kSilo) + "[theory]\nslope = \"tangent\"\nflow = \"thik\"\n"),
                       "theory.flow");
  EXPECT_EQ(d.expected, "one of: \"thin\", \"thick\"; did you mean \"thin\"?");
  EXPECT_EQ(
      problem_for(load(std::string(kSilo) + "[theory]\nslope = \"tangent\"\n"), "theory.slope").expected,
      "one of: \"linear\", \"tan\"");
}

TEST(scene_loader, MissingRequiredKeyAtTheTableHeader) {
  auto d = problem_for(load("[scene]\nname = \"x\"\n\n  [silo]\nQ = 0.3\n"), "silo.L");
  EXPECT_EQ(d.line, 4);
  EXPECT_EQ(d.column, 3);
  EXPECT_EQ(d.message, "missing required key 'L' in [silo]");
}

TEST(scene_loader, MissingTableReportsEachRequiredKeyAtFileStart) {
  auto r = load("[theory]\nv0 = 1\n");
  ASSERT_EQ(r.problems.size(), 2u) << dump(r);
  EXPECT_EQ(r.problems[0].format(),
            "t.toml:1:1: silo.L: missing required key 'L' in [silo] (expected L > 0, in lattice constants)");
  EXPECT_EQ(r.problems[1].key, "silo.Q");
  EXPECT_EQ(r.problems[1].line, 1);
  EXPECT_EQ(r.problems[1].column, 1);
}

TEST(scene_loader, MixtureMissingKeysAtItsHeader) {
  auto r = load("[silo]\nL = 200\n\n[mixture]\nQ_up = 0.1\ntheta_dn_deg = 20\n");
  ASSERT_EQ(r.problems.size(), 2u) << dump(r);
  EXPECT_EQ(r.problems[0].key, "mixture.Q_dn");
  EXPECT_EQ(r.problems[0].line, 4);
  EXPECT_EQ(r.problems[1].key, "mixture.theta_up");
  EXPECT_EQ(r.problems[1].line, 4);
  EXPECT_EQ(r.problems[1].expected, "theta_up or theta_up_deg, -pi/2 < theta_up < pi/2");
}

TEST(scene_loader, AngleGivenTwiceAsRadiansAndDegrees) {
  auto d = problem_for(load(std::string(kSilo) + "[theory]\ntheta_rep = 1.0\nv0 = 1\ntheta_rep_deg = 57\n"),
                       "theory.theta_rep_deg");
  EXPECT_EQ(d.line, 7);
  EXPECT_EQ(d.column, 1);
  EXPECT_EQ(d.message, "given twice, as theta_rep and theta_rep_deg");
}

TEST(scene_loader, NonFiniteNumbersAreRejected) {
  auto r = load("[silo]\nL = inf\nQ = nan\n[theory]\nlambda = -inf\n");
  ASSERT_EQ(r.problems.size(), 3u) << dump(r);
  EXPECT_EQ(r.problems[0].format(),
            "t.toml:2:5: silo.L: inf is not a finite number (expected a finite float, L > 0)");
  EXPECT_EQ(r.problems[1].key, "silo.Q");
  EXPECT_EQ(r.problems[1].message, "nan is not a finite number");
  EXPECT_EQ(r.problems[2].key, "theory.lambda");
  EXPECT_EQ(r.problems[2].line, 5);
  EXPECT_EQ(r.problems[2].message, "-inf is not a finite number");
}

TEST(scene_loader, SeveralProblemsAreAllReportedInLineOrder) {
  auto r = load_scene_file(kData / "several_problems.toml");
  EXPECT_FALSE(r.scene);
  std::vector<std::pair<int, std::string>> got;
  for (const auto& d : r.problems) got.emplace_back(d.line, d.key);
  const std::vector<std::pair<int, std::string>> want = {{5, "silo.Q"},
                                                         {6, "silo.L"},
                                                         {7, "silo.Qx"},
                                                         {10, "theory.v0"},
                                                         {12, "theory.theta_rep_deg"},
                                                         {15, "theory.points"},
                                                         {18, "lattice.epsilon"}};
  EXPECT_EQ(got, want) << dump(r);
  EXPECT_EQ(r.problems.at(0).file, (kData / "several_problems.toml").string());
}

TEST(scene_loader, SyntaxErrorAtTheParsersPosition) {
  const auto file = kData / "syntax_error.toml";
  auto r = load_scene_file(file);
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  const auto& d = r.problems[0];
  EXPECT_EQ(d.line, 6);
  EXPECT_EQ(d.column, 5);
  EXPECT_EQ(d.key, "");
  EXPECT_EQ(d.format().rfind(file.string() + ":6:5: syntax error: ", 0), 0u) << d.format();
}

TEST(scene_loader, DuplicateKeyIsASyntaxError) {
  auto r = load("[silo]\nL = 200\nL = 300\n");
  ASSERT_EQ(r.problems.size(), 1u) << dump(r);
  EXPECT_EQ(r.problems[0].line, 3);
  EXPECT_NE(r.problems[0].message.find("syntax error"), std::string::npos);
}

TEST(scene_loader, UnreadableFile) {
  const auto missing = kData / "no-such-scene.toml";
  auto r = load_scene_file(missing);
  EXPECT_FALSE(r.scene);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].format(),
            missing.string() + ":1:1: cannot read (expected a readable TOML scene file)");
  auto dir = load_scene_file(kData);
  ASSERT_EQ(dir.problems.size(), 1u);
  EXPECT_EQ(dir.problems[0].message, "cannot read (a directory)");
}

TEST(scene_loader, FormatWithoutKeyOrExpectation) {
  EXPECT_EQ((Diagnostic{"f.toml", 3, 7, "", "syntax error: bad", ""}.format()),
            "f.toml:3:7: syntax error: bad");
  EXPECT_EQ((Diagnostic{"--set", 2, 9, "silo.L", "-1 is out of range", "L > 0"}.format()),
            "--set:2:9: silo.L: -1 is out of range (expected L > 0)");
}

// Issue 17 item 4: a file that never ends (/dev/zero) was read without limit.
TEST(scene_loader, AFileThatNeverEndsIsRefusedAtItsBound) {
  auto r = load_scene_file("/dev/zero");
  EXPECT_FALSE(r.scene);
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0].message,
            "more than 16 MiB, far more than a scene file holds; is it the right file?");
}

// Issue 17 item 10: a newline, tab or NUL went raw into the header lines; '/' or ".." in the name would move
// the default output directory out/<name>.
TEST(scene_loader, SceneTextIsOneLineAndTheNameNamesADirectory) {
  for (const std::string& bad :
       {std::string("description = \"a\\nb\""), std::string("description = \"a\\tb\""),
        std::string("name = \"x\\u0000y\""), std::string("name = \"../up\""), std::string("name = \"a/b\""),
        std::string("name = \"..\"")}) {
    auto r = load(std::string(kSilo) + "[scene]\n" + bad + "\n");
    EXPECT_FALSE(r.scene) << bad;
    ASSERT_EQ(r.problems.size(), 1u) << bad;
    EXPECT_EQ(r.problems[0].line, 5) << bad;
  }
  auto ok = load(std::string(kSilo) + "[scene]\nname = \"mixture <A> & more\"\n");
  ASSERT_TRUE(ok.scene);
  EXPECT_EQ(ok.scene->name, "mixture <A> & more");
}

// Issue 17 item 13: 2^53 + 1 compared as a double equals 2^53 and passed the documented maximum.
TEST(scene_loader, IntegerBoundsAreComparedAsIntegers) {
  auto d = problem_for(load(std::string(kSilo) + "[lattice]\nseed = 9007199254740993\n"), "lattice.seed");
  EXPECT_EQ(d.message, "9007199254740993 is out of range");
  EXPECT_TRUE(load(std::string(kSilo) + "[lattice]\nseed = 9007199254740992\n").scene);
}

// Issue 17 item 14: lattice.mu in a mixture was ignored without a word.
TEST(scene_loader, AKeyTheSceneDoesNotUseIsReportedAtItsLine) {
  const std::string mixture =
      "[silo]\nL = 60\n[mixture]\nQ_up = 0.1\nQ_dn = 0.1\ntheta_up_deg = 57\ntheta_dn_deg = 48\n";
  auto d = problem_for(load(mixture + "[lattice]\nmu = 0.9\n"), "lattice.mu");
  EXPECT_EQ(d.line, 9);
  EXPECT_NE(d.message.find("unused by this scene"), std::string::npos) << d.message;
  auto one = problem_for(load(std::string(kSilo) + "[lattice]\nmu_up = 0.3\n"), "lattice.mu_up");
  EXPECT_NE(one.message.find("two species in a one-species scene"), std::string::npos) << one.message;
  // Keys of a rule the scene does not use: thick flow's angle under thin flow (theta_n is read under
  // thick flow: scene_files.ThickFlowScene), the drop feed's height under the surface feed, and
  // erosion's rules with erosion off.
  for (const auto& [text, key] :
       {std::pair{"[theory]\nflow = \"thin\"\ntheta_n_deg = 45\n", "theory.theta_n_deg"},
        std::pair{"[lattice]\nfeed = \"surface\"\ndrop_height = 3\n", "lattice.drop_height"},
        std::pair{"[lattice]\nerosion = \"off\"\nloose_steps = 3\n", "lattice.loose_steps"},
        std::pair{"[lattice]\nerosion_release = \"fall\"\nrun_mature = 0.2\n", "lattice.run_mature"}}) {
    auto u = problem_for(load(std::string(kSilo) + text), key);
    EXPECT_NE(u.message.find("unused by this scene"), std::string::npos) << text << u.message;
  }
  EXPECT_TRUE(load(std::string(kSilo) + "[lattice]\nfeed = \"drop\"\ndrop_height = 3\n").scene);
  EXPECT_TRUE(load(mixture + "[lattice]\nmu_up = 0.3\nmu_dn = 0.1\n").scene);
}

}  // namespace
