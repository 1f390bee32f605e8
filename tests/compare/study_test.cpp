// compare::analyse on synthetic ensembles whose truth is known: members built from the continuum's closed
// forms plus independent noise, combined by the lattice's own combine_members (so theta(x) comes from the
// members' h(x) through the same windowed slope as on the lattice). analyse must give back the parameters
// within their errors, choose the outer region where theta(x) follows theta_rep - c/x, and find r.
#include "silofill/compare/study.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "silofill/compare/continuum_cost.hpp"
#include "silofill/continuum/mixture.hpp"
#include "silofill/lattice/ensemble.hpp"

namespace silofill::compare {
namespace {

constexpr int kL = 200, kMembers = 16;
constexpr double kThetaRep = 1.0, kC = 8.0;  // theta(x) = theta_rep - c/x in the outer region
constexpr double kV0 = 0.8, kA = 2.0;        // v(x) = v0 - a/x
constexpr double kQ = 0.3, kR = 0.4;         // mixture: Q_up = Q_dn = Q/2, closure A with r

struct Truth {
  double kink_end = 0;  // theta(x) has an extra steep deficit below this x (0: none)
  bool mixture = false;
  double r_change = 0;  // mixture: r(x) = kR + r_change (x/L - 1/2) instead of one r (0: one r)
};

double theta_true(double x, const Truth& t) {
  double th = kThetaRep - kC / x;
  if (x < t.kink_end) th -= 0.4 * (t.kink_end - x) / 30.0;  // the lattice's rise out of the inner region
  return th;
}

lattice::EnsembleProfiles synthetic(const Truth& t, std::uint64_t seed) {
  lattice::LatticeParams params;
  params.columns = kL;
  params.Q = kQ;
  params.members = kMembers;
  params.two_species = t.mixture;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<lattice::MemberProfiles> members;
  for (int m = 0; m < kMembers; ++m) {
    lattice::MemberProfiles p;
    double h = 0;
    for (int b = 0; b < kL; ++b) {
      const double x = b + 0.5;
      if (b > 0) h += std::tan(theta_true(x - 0.5, t));  // the slope between columns b - 1 and b
      p.h.push_back(h + 0.2 * gauss(rng));
      const double R = kQ * x / (kV0 * kL), v = kV0 - kA / x;
      if (!t.mixture) {
        const double Rm = R * (1 + 0.02 * gauss(rng));
        p.R.push_back(Rm);
        p.J.push_back(v * Rm * (1 + 0.01 * gauss(rng)));
        continue;
      }
      const continuum::MixtureFractions f = continuum::mixture_fractions(x, kL, kQ / 2, kQ / 2, kR);
      // logit f = r(x) ln(x/L) (Q_up = Q_dn); with one r this is the closed form's f_up.
      const double logit = (kR + t.r_change * (x / kL - 0.5)) * std::log(x / kL);
      const double f_up = 1.0 / (1.0 + std::exp(-logit));
      const double up = R * f_up * (1 + 0.02 * gauss(rng)), dn = R * (1 - f_up) * (1 + 0.02 * gauss(rng));
      p.R.push_back(up + dn);
      p.R_up.push_back(up);
      p.J.push_back(v * (up + dn));
      p.J_up.push_back(v * up);
      const std::int64_t n = 4000;
      std::binomial_distribution<std::int64_t> deposit(n, f.phi_up);
      p.deposited.push_back(n);
      p.deposited_up.push_back(deposit(rng));
    }
    members.push_back(std::move(p));
  }
  return lattice::combine_members(params, std::move(members));
}

continuum::TheoryParams theory(bool mixture) {
  continuum::TheoryParams th;
  th.L = kL;
  th.Q = kQ;
  th.theta_rep = kThetaRep;
  if (mixture) th.mixture = continuum::MixtureParams{kQ / 2, kQ / 2, 0.9, 0.6, std::nullopt};
  return th;
}

StudyOptions options(int bootstrap) {
  StudyOptions o;
  o.bootstrap_resamples = bootstrap;
  o.run_continuum = false;
  return o;
}

double pull(Measurement m, double truth) { return (m.value - truth) / m.error; }

// One species: theta_rep, c (hence gamma = v/c), v0 and a come back within 4 sigma; the outer region is the
// whole search window [0.5 L, 0.9 L) because theta follows the law there.
TEST(Study, RecoversTheOneSpeciesParameters) {
  const lattice::EnsembleProfiles e = synthetic({}, 1);
  const Study st = analyse(e, theory(false), {}, options(0));
  const OneSpeciesStudy& o = st.one;
  EXPECT_TRUE(o.region.found) << o.region.reason;
  EXPECT_DOUBLE_EQ(o.outer_lo, e.x[static_cast<std::size_t>(e.outer_first)]);
  EXPECT_LT(std::abs(pull(o.outer.theta_rep, kThetaRep)), 4.0);
  EXPECT_LT(std::abs(pull(o.outer.c, kC)), 4.0);
  EXPECT_LT(std::abs(pull(o.velocity.v0, kV0)), 4.0);
  EXPECT_LT(std::abs(pull(o.velocity.a, kA)), 4.0);
  // gamma = v/c with v the mean velocity of the outer region (v0 - a/x there, about v0 - a/140)
  const double v_outer = kV0 - kA / 140.0, gamma = v_outer / kC;
  EXPECT_LT(std::abs(o.gamma.value - gamma), 4.0 * o.gamma.error + 0.01 * gamma);
  EXPECT_FALSE(st.mixture);
  std::cout << "[measured] theta_rep = " << o.outer.theta_rep.value << " +- " << o.outer.theta_rep.error
            << ", c = " << o.outer.c.value << " +- " << o.outer.c.error << ", v0 = " << o.velocity.v0.value
            << ", a = " << o.velocity.a.value << "; " << o.region.reason << "\n";
}

// The outer region leaves out the steep rise out of the inner region (theta_rep - c/x - 0.4 (130 - x)/30
// below x = 130): fitted over the whole search window the extrapolated theta_rep is biased by many sigma;
// with the criterion it is within 4 sigma.
TEST(Study, OuterRegionLeavesOutTheRiseOutOfTheInnerRegion) {
  const Truth kink{130.0, false};
  const lattice::EnsembleProfiles e = synthetic(kink, 2);
  const Study st = analyse(e, theory(false), {}, options(0));
  const OneSpeciesStudy& o = st.one;
  EXPECT_TRUE(o.region.found) << o.region.reason;
  EXPECT_GE(o.outer_lo, 125.0);
  EXPECT_LT(std::abs(pull(o.outer.theta_rep, kThetaRep)), 4.0) << o.region.reason;
  const OuterAngleFit whole = fit_outer_angle(e.x, e.theta, e.theta_err, e.x[100], e.x[179]);
  EXPECT_GT(std::abs(pull(whole.theta_rep, kThetaRep)), 10.0);
  std::cout << "[measured] with the rise: region [" << o.outer_lo << ", " << o.outer_hi
            << "], theta_rep = " << o.outer.theta_rep.value << " +- " << o.outer.theta_rep.error
            << "; over [100.5, 179.5]: " << whole.theta_rep.value << " +- " << whole.theta_rep.error << "\n";
}

// The mixture: r within 4 sigma of its truth on an automatic range, closure A chosen over B, the measured
// Phi_up consistent with both predictions from r, and the bootstrap error of the same size as the fit's.
TEST(Study, RecoversTheMixtureExponent) {
  const lattice::EnsembleProfiles e = synthetic({0.0, true}, 3);
  const Study st = analyse(e, theory(true), {}, options(100));
  const MixtureStudy& m = st.mix;
  ASSERT_TRUE(m.ok) << (m.notes.empty() ? "" : m.notes.front());
  EXPECT_LT(std::abs(pull(m.exponent.r, kR)), 4.0);
  EXPECT_LT(std::abs(m.exponent.logit_at_L.value), 4.0 * m.exponent.logit_at_L.error);
  ASSERT_TRUE(m.closures_ok);
  EXPECT_EQ(m.closure_table.best_name(), "closure A (power law)") << to_text(m.closure_table);
  ASSERT_GT(m.phi.points, 5);
  const double n = m.phi.points, bound = n + 4.0 * std::sqrt(2.0 * n);
  EXPECT_LT(m.phi.chi2, bound);
  double band2 = 0;
  for (std::size_t i = 0; i < m.phi.band.size(); ++i)
    band2 += std::pow(m.phi.band[i] / m.phi.measured_err[i], 2);
  EXPECT_LT(m.phi.chi2_closed, bound + 2.0 * band2);
  ASSERT_EQ(st.bootstrap.estimates.size(), headline_names().size());
  const double se = st.bootstrap.estimates[7].standard_error;
  EXPECT_GT(se, 0.5 * m.exponent.r.error);
  EXPECT_LT(se, 2.0 * m.exponent.r.error);
  EXPECT_TRUE(m.flux_ok);
  // The fixed window [0.15 L, 0.8 L]: one r describes it.
  ASSERT_TRUE(m.fixed_window_ok) << (m.notes.empty() ? "" : m.notes.back());
  EXPECT_NEAR(m.fixed_window.range.x_lo, 0.15 * kL, 1.0);
  EXPECT_NEAR(m.fixed_window.range.x_hi, 0.8 * kL, 1.0);
  EXPECT_LT(std::abs(pull(m.fixed_window.r, kR)), 4.0);
  EXPECT_LT(m.fixed_window.global.chi2_per_dof(), 3.0);
  std::cout << "[measured] fixed window r = " << m.fixed_window.r.value << " +- " << m.fixed_window.r.error
            << ", chi2/dof " << m.fixed_window.global.chi2_per_dof() << "\n";
  std::cout << "[measured] r = " << m.exponent.r.value << " +- " << m.exponent.r.error << " (bootstrap " << se
            << ") on [" << m.exponent.range.x_lo << ", " << m.exponent.range.x_hi << "]; Phi chi2 "
            << m.phi.chi2 << " / " << m.phi.points << " (closed form " << m.phi.chi2_closed << ")\n";
}

// An exponent that changes across the pile (r from 0.15 to 0.65 between the far wall and the pouring wall)
// fails the fixed-window test: chi2/dof far above 3, where one r holds it is about 1 (test above).
TEST(Study, FixedWindowRejectsAnExponentThatChangesAcrossThePile) {
  const lattice::EnsembleProfiles e = synthetic({0.0, true, 0.5}, 3);
  const Study st = analyse(e, theory(true), {}, options(0));
  ASSERT_TRUE(st.mix.fixed_window_ok) << (st.mix.notes.empty() ? "" : st.mix.notes.back());
  EXPECT_GT(st.mix.fixed_window.global.chi2_per_dof(), 3.0);
  std::cout << "[measured] changing r: fixed window chi2/dof " << st.mix.fixed_window.global.chi2_per_dof()
            << "\n";
}

// The continuum overlay runs with the fitted parameters and says which it used.
// One species: the overlay is the joint fit's AIC-best form, drawn at the lattice's columns.
TEST(Study, OverlayIsTheJointFitsBestForm) {
  const lattice::EnsembleProfiles e = synthetic({}, 4);
  StudyOptions o = options(0);
  o.run_continuum = true;
  const Study st = analyse(e, theory(false), {}, o);
  const JointFormFit* best = st.joint.best_fit();
  ASSERT_NE(best, nullptr) << st.joint_note;
  ASSERT_TRUE(st.overlay.ok) << st.overlay.note;
  EXPECT_DOUBLE_EQ(st.overlay.theory.theta_rep, best->best.theta_rep);
  EXPECT_DOUBLE_EQ(st.overlay.theory.gamma, best->best.gamma);
  EXPECT_DOUBLE_EQ(st.overlay.theory.v0, best->best.v0);
  EXPECT_DOUBLE_EQ(st.overlay.theory.Q, best->best.q * theory(false).Q);
  EXPECT_EQ(st.overlay.theory.slope, continuum::SlopeModel::tangent);
  EXPECT_EQ(st.overlay.profiles.x, e.x);
  ASSERT_EQ(st.overlay.profiles.R.size(), best->model.R.size());
  for (std::size_t i = 0; i < best->model.R.size(); ++i)
    if (std::isfinite(best->model.R[i])) {
      EXPECT_EQ(st.overlay.profiles.R[i], best->model.R[i]) << i;
    }
  EXPECT_NE(st.overlay.note.find("joint fit"), std::string::npos) << st.overlay.note;
  EXPECT_FALSE(st.consistency.empty());
}

// Without the joint fit (and for mixtures) the overlay is assembled from the one-by-one fits.
TEST(Study, OverlayUsesTheFittedParameters) {
  const lattice::EnsembleProfiles e = synthetic({}, 4);
  StudyOptions o = options(0);
  o.run_continuum = true;
  o.joint_fit = false;
  continuum::pde::PdeParams pde;
  pde.N = 100;
  const Study st = analyse(e, theory(false), pde, o);
  ASSERT_TRUE(st.overlay.ok) << st.overlay.note;
  EXPECT_DOUBLE_EQ(st.overlay.theory.v0, st.one.velocity.v0.value);
  // theta_rep and gamma from the exchange law, which the thin-flow steady state obeys exactly; lambda is the
  // R_t fit's ell = lambda/gamma times that gamma.
  ASSERT_TRUE(st.one.law.fit) << st.one.law.why_not;
  EXPECT_DOUBLE_EQ(st.overlay.theory.theta_rep, st.one.law.fit->theta_rep.value);
  EXPECT_DOUBLE_EQ(st.overlay.theory.gamma, st.one.law.fit->gamma.value);
  const RtFormFit& best = st.one.rt[static_cast<std::size_t>(st.one.velocity_forms.best)];
  if (best.status == RtFitStatus::ok) {
    EXPECT_DOUBLE_EQ(st.overlay.theory.lambda, best.ell.value * st.overlay.theory.gamma);
  }
  EXPECT_NE(st.overlay.note.find("v0 = "), std::string::npos) << st.overlay.note;
  EXPECT_NE(st.overlay.note.find("from the exchange law"), std::string::npos) << st.overlay.note;
  EXPECT_FALSE(st.overlay.profiles.x.empty());
}

// The errors are right: over 24 independent synthetic mixtures the scatter of r about its truth matches
// the fit's error and the bootstrap's (the ratio's own uncertainty with 24 samples is about 15 %; the
// bounds [0.6, 1.6] allow 3 of those). The same for theta_rep of one species.
TEST(Study, FitAndBootstrapErrorsMatchTheScatterOverEnsembles) {
  constexpr int kEnsembles = 24;
  double r2 = 0, r_fit = 0, r_boot = 0, t2 = 0, t_fit = 0, t_boot = 0;
  for (int k = 0; k < kEnsembles; ++k) {
    const Study mix = analyse(synthetic({0.0, true}, 100 + k), theory(true), {}, options(50));
    ASSERT_TRUE(mix.mix.ok);
    r2 += std::pow(mix.mix.exponent.r.value - kR, 2);
    r_fit += mix.mix.exponent.r.error / kEnsembles;
    r_boot += mix.bootstrap.estimates[7].standard_error / kEnsembles;
    const Study one = analyse(synthetic({}, 200 + k), theory(false), {}, options(50));
    t2 += std::pow(one.one.outer.theta_rep.value - kThetaRep, 2);
    t_fit += one.one.outer.theta_rep.error / kEnsembles;
    t_boot += one.bootstrap.estimates[0].standard_error / kEnsembles;
  }
  const double r_sd = std::sqrt(r2 / kEnsembles), t_sd = std::sqrt(t2 / kEnsembles);
  std::cout << "[measured] r: scatter " << r_sd << ", fit error " << r_fit << ", bootstrap " << r_boot
            << "; theta_rep: scatter " << t_sd << ", fit error " << t_fit << ", bootstrap " << t_boot << "\n";
  for (const double ratio : {r_fit / r_sd, r_boot / r_sd, t_fit / t_sd, t_boot / t_sd}) {
    EXPECT_GT(ratio, 0.6);
    EXPECT_LT(ratio, 1.6);
  }
}

TEST(Study, RefusesAnEnsembleWithoutMembers) {
  lattice::EnsembleProfiles e;
  EXPECT_THROW(analyse(e, theory(false), {}, options(0)), std::invalid_argument);
}

// The work-precision study's solves have a step budget (issue 17: a grid whose transient oscillates instead
// of settling ran for ever): the scene's continuum.max_steps caps the study's own, and a reference grid that
// runs out of it is a failure that names the grid and the budget.
TEST(Study, ContinuumCostSolvesHaveAStepBudget) {
  continuum::TheoryParams t;
  t.theta_rep = 57.0 * M_PI / 180.0;
  continuum::pde::PdeParams d;
  d.N = 50;
  d.max_steps = 3;
  try {
    (void)continuum_cost(t, d, 1);
    ADD_FAILURE() << "a reference grid over its step budget was solved";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("N = 400: "), std::string::npos) << what;
    EXPECT_NE(what.find("step budget of 3 time steps"), std::string::npos) << what;
    EXPECT_NE(what.find("at most 3 steps"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace silofill::compare
