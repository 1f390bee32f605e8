// The joint fit of the continuum to lattice-like profiles (compare/joint_fit.hpp): the model function
// against the closed forms, and the fit as a fit: profiles made by the continuum at known parameters, noise
// of a known sigma added, fitted back (issue 34 item 6).
#include "silofill/compare/joint_fit.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <random>

#include "silofill/continuum/pde/profiles.hpp"
#include "silofill/continuum/pde/steady.hpp"

namespace silofill::compare {
namespace {

constexpr double kL = 100, kQ = 0.3;

std::vector<double> columns(double L) {
  std::vector<double> x;
  for (int b = 0; b < static_cast<int>(L); ++b) x.push_back(b + 0.5);
  return x;
}

JointParams truth(VelocityForm form) {
  JointParams p{1.0, 0.04, 0.4, 0.0, 0.7};
  if (form != VelocityForm::constant) p.lambda = 0.05;
  return p;
}

TEST(JointModel, NewtonSteadyStateIsTheClosedFormAtTheColumns) {
  for (VelocityForm form : {VelocityForm::constant, VelocityForm::conservative}) {
    const JointParams p = truth(form);
    const std::vector<double> x = columns(kL);
    const JointModelProfiles m = joint_model(form, p, kL, kQ, x, 2);
    const double ell = p.lambda / p.gamma;
    for (std::size_t b = 0; b < x.size(); ++b) {
      if (x[b] < 5) continue;  // the tangent slope's wall zone: theta_rep - v/(gamma x) below -pi/2 there
      const double R = p.q * kQ * (x[b] + ell) / (p.v0 * kL);
      const double theta = p.theta_rep - p.v0 / (p.gamma * x[b] + p.lambda);
      // The steady criterion is 1e-9 Q/L on the rates; the faces carry the closed form exactly (physics.md
      // §3 case 18), so what is left is the Newton solve's own error.
      EXPECT_NEAR(m.R[b], R, 1e-7 * R) << to_string(form) << " x = " << x[b];
      EXPECT_NEAR(m.theta[b], theta, 1e-7) << to_string(form) << " x = " << x[b];
      EXPECT_NEAR(m.J[b], p.q * kQ * x[b] / kL, 1e-7 * p.q * kQ) << to_string(form) << " x = " << x[b];
    }
    // h is the integral of tan(theta): its slope between columns is tan of the angle between them.
    for (std::size_t b = 40; b + 1 < x.size(); b += 10) {
      const double slope = m.h[b + 1] - m.h[b];
      EXPECT_NEAR(std::atan(slope), 0.5 * (m.theta[b] + m.theta[b + 1]), 1e-3) << to_string(form);
    }
  }
}

TEST(JointModel, ImplicitFormsFollowTheRtEquationAndThePinnedExchange) {
  for (VelocityForm form : {VelocityForm::paper, VelocityForm::minus}) {
    const JointParams p = truth(form);
    const std::vector<double> x = columns(kL);
    const JointModelProfiles m = joint_model(form, p, kL, kQ, x, 2);
    const double Qr = p.q * kQ, A = p.lambda * Qr / (p.v0 * kL * p.gamma);
    const double s = form == VelocityForm::paper ? 1.0 : -1.0;
    for (std::size_t b = 10; b < x.size(); ++b) {
      EXPECT_NEAR(m.R[b] + s * A * std::log(m.R[b] * p.v0 / Qr), Qr * x[b] / (p.v0 * kL), 1e-10);
      EXPECT_NEAR(p.gamma * (p.theta_rep - m.theta[b]) * m.R[b], Qr / kL, 1e-12);
      EXPECT_NEAR(m.J[b], (p.v0 + p.lambda * (m.theta[b] - p.theta_rep)) * m.R[b], 1e-12);
    }
  }
}

TEST(JointModel, ParametersOutsideTheDomainAreRejected) {
  JointParams p = truth(VelocityForm::constant);
  p.gamma = -1;
  EXPECT_THROW(joint_model(VelocityForm::constant, p, kL, kQ, columns(kL), 1), OutsideModelDomain);
  p = truth(VelocityForm::constant);
  p.theta_rep = 2.0;
  EXPECT_THROW(joint_model(VelocityForm::paper, p, kL, kQ, columns(kL), 1), OutsideModelDomain);
}

// Profiles of the continuum at `p` with Gaussian noise of the given relative (R, J) and absolute (theta)
// sigma; `members` > 0 makes that many members whose mean carries that sigma.
JointFitData synthetic(VelocityForm form, const JointParams& p, std::uint64_t seed, int members) {
  JointFitData d;
  d.L = kL;
  d.Q = kQ;
  d.x = columns(kL);
  const JointModelProfiles m = joint_model(form, p, kL, kQ, d.x, 1);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  const std::size_t n = d.x.size();
  auto sig = [&](std::size_t b) {
    return std::array<double, 3>{0.02 * std::abs(m.R[b]) + 1e-3, 0.01, 0.02 * std::abs(m.J[b]) + 1e-3};
  };
  d.R_err.resize(n);
  d.theta_err.resize(n);
  d.J_err.resize(n);
  d.R.resize(n);
  d.theta.resize(n);
  d.J.resize(n);
  if (members == 0) {
    for (std::size_t b = 0; b < n; ++b) {
      const auto s = sig(b);
      d.R_err[b] = s[0];
      d.theta_err[b] = s[1];
      d.J_err[b] = s[2];
      d.R[b] = m.R[b] + s[0] * z(rng);
      d.theta[b] = m.theta[b] + s[1] * z(rng);
      d.J[b] = m.J[b] + s[2] * z(rng);
    }
    return d;
  }
  const double root = std::sqrt(static_cast<double>(members));
  for (int k = 0; k < members; ++k) {
    std::vector<double> R(n), th(n), J(n);
    for (std::size_t b = 0; b < n; ++b) {
      const auto s = sig(b);
      R[b] = m.R[b] + root * s[0] * z(rng);
      th[b] = m.theta[b] + root * s[1] * z(rng);
      J[b] = m.J[b] + root * s[2] * z(rng);
    }
    d.R_members.push_back(R);
    d.theta_members.push_back(th);
    d.J_members.push_back(J);
  }
  for (std::size_t b = 0; b < n; ++b) {
    auto mean_err = [&](const std::vector<std::vector<double>>& c, double& mean, double& err) {
      double s = 0, s2 = 0;
      for (const auto& v : c) s += v[b];
      mean = s / members;
      for (const auto& v : c) s2 += (v[b] - mean) * (v[b] - mean);
      err = std::sqrt(s2 / (members - 1) / members);
    };
    mean_err(d.R_members, d.R[b], d.R_err[b]);
    mean_err(d.theta_members, d.theta[b], d.theta_err[b]);
    mean_err(d.J_members, d.J[b], d.J_err[b]);
  }
  return d;
}

// Each parameter within 2 sigma of the truth in at least `need` of `seeds` seeds. With errors of known sigma
// (members = 0) a correct fit covers 95.4 %: the 90 % (45 of 50) fails it with probability 2.7 %
// (binomial). With the sandwich over n members the covariance is itself estimated, and the coverage is that
// of Student's t with n - 1 degrees of freedom (94.0 % at 2 sigma for n = 20): 43 of 50 fails a correct
// fit with probability 0.9 %.
void expect_coverage(VelocityForm form, int members, int seeds, int need) {
  const JointParams p = truth(form);
  JointParams start = p;
  start.theta_rep *= 1.05;
  start.gamma *= 0.7;
  start.v0 *= 1.2;
  start.q *= 0.9;
  if (form != VelocityForm::constant) start.lambda *= 0.5;
  JointFitOptions o;
  o.forms = {form};
  o.cells_per_column = 1;
  o.theta_stride = 1;
  std::map<std::string, int> inside;
  int fitted = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    const JointFitData d = synthetic(form, p, 1000 + static_cast<std::uint64_t>(seed), members);
    const JointFit fit = fit_joint(d, start, o);
    const JointFormFit& f = fit.forms.front();
    ASSERT_TRUE(f.ok) << f.note;
    if (!f.fit.ok()) continue;
    ++fitted;
    const std::map<std::string, double> want{
        {"theta_rep", p.theta_rep}, {"gamma", p.gamma}, {"v0", p.v0}, {"q", p.q}, {"lambda", p.lambda}};
    for (const std::string& name : f.fit.names) {
      const Measurement m = f.parameter(name);
      if (std::abs(m.value - want.at(name)) <= 2 * m.error) ++inside[name];
    }
  }
  EXPECT_GE(fitted, need) << to_string(form);
  EXPECT_EQ(inside.size(), form == VelocityForm::constant ? 4u : 5u) << "a parameter never covered";
  for (const auto& [name, count] : inside)
    EXPECT_GE(count, need) << to_string(form) << " " << name << ": " << count << " of " << seeds;
}

TEST(JointFit, RecoversKnownParametersWithinTwoSigmaConstant) {
  expect_coverage(VelocityForm::constant, 0, 50, 45);
}
TEST(JointFit, RecoversKnownParametersWithinTwoSigmaConservative) {
  expect_coverage(VelocityForm::conservative, 0, 50, 45);
}
TEST(JointFit, RecoversKnownParametersWithinTwoSigmaPaper) {
  expect_coverage(VelocityForm::paper, 0, 50, 45);
}
TEST(JointFit, RecoversKnownParametersWithinTwoSigmaMinus) {
  expect_coverage(VelocityForm::minus, 0, 50, 45);
}
// The members' covariance (the sandwich) with 20 members.
TEST(JointFit, MembersCovarianceGivesCoverageToo) { expect_coverage(VelocityForm::conservative, 20, 50, 43); }
// And with 8, the size of the runs in docs/compare.md. Student's t with 7 degrees of freedom covers 91.4 %
// at 2 sigma; 84 of 100 fails a correct fit with probability 0.5 % per parameter. Without the averaged
// weights (JointFitOptions::smooth_weights = 0) 80-83 of 100 were inside (rms pulls 1.6-1.8, against t's
// 1.18): the weights and the sandwich then come from the same noisy spread.
TEST(JointFit, MembersCovarianceGivesCoverageWithEightMembers) {
  expect_coverage(VelocityForm::conservative, 8, 100, 84);
}

// Two species' parameters, v0 = 0.4 and q = 0.7 throughout.
JointParams mixture(double theta_up, double theta_dn, double gamma, double lambda = 0) {
  JointParams p;
  p.theta_up = theta_up;
  p.theta_dn = theta_dn;
  p.gamma = gamma;
  p.v0 = 0.4;
  p.q = 0.7;
  p.lambda = lambda;
  return p;
}

// Closure A's model is its exact steady state (the paper's Eqs. 4-7 with r = gamma psi L/(q Q), theta =
// theta_dn + psi f - q Q/(gamma L), R = q Q x/(L v(theta))). Held here to what the PDE itself settles to: the
// Newton steady state of closure A with the velocity correction, at N = L, 2 L and 4 L. The PDE's
// difference from the model at the faces shrinks at first order (the upwind scheme).
continuum::pde::PdeProfiles closure_a_pde(const JointParams& p, int cells_per_column) {
  continuum::TheoryParams th;
  th.L = kL;
  th.Q = p.q * kQ;
  th.v0 = p.v0;
  th.gamma = p.gamma;
  th.theta_rep = p.theta_up;
  th.lambda = p.lambda;
  th.slope = continuum::SlopeModel::linear;
  th.mixture = continuum::MixtureParams{th.Q * 0.5, th.Q * 0.5, p.theta_up, p.theta_dn, {}};
  continuum::pde::PdeParams pde;
  pde.method = continuum::pde::Method::newton;
  pde.advection = continuum::pde::Advection::conservative;
  pde.closure = continuum::pde::Closure::A;
  pde.N = cells_per_column * static_cast<int>(kL);
  const continuum::pde::SteadyResult r = continuum::pde::solve_steady(th, pde);
  EXPECT_TRUE(r.run.steady);
  return continuum::pde::profiles(r.run.problem, r.run.y);
}

TEST(JointMixtureModel, ClosureAIsThePdesSteadyState) {
  const JointParams p = mixture(1.0, 0.6, 0.01, 0.05);
  std::vector<double> faces;  // integer x, where the PDE's R and slope live
  for (int b = 10; b < static_cast<int>(kL); b += 7) faces.push_back(b);
  const JointModelProfiles m = joint_mixture_model(MixtureClosure::A, p, kL, kQ, 0.5, faces, 1);
  std::array<double, 3> worst{};
  for (int k = 0; k < 3; ++k) {
    const continuum::pde::PdeProfiles pde = closure_a_pde(p, 1 << k);
    for (std::size_t i = 0; i < faces.size(); ++i) {
      std::size_t j = 0;
      while (j < pde.x.size() && std::abs(pde.x[j] - faces[i]) > 1e-9) ++j;
      ASSERT_LT(j, pde.x.size()) << "no face at x = " << faces[i];
      const double R = pde.R_up[j] + pde.R_dn[j];
      for (double e : {std::abs(pde.R_up[j] / R - m.f[i]), std::abs(pde.theta[j] - m.theta[i]),
                       std::abs(R / m.R[i] - 1), std::abs(pde.phi_dn[j] - m.phi_dn[i])})
        worst[static_cast<std::size_t>(k)] = std::max(worst[static_cast<std::size_t>(k)], e);
    }
  }
  // First order: each halving of the cells halves the largest difference (the model is the limit).
  EXPECT_NEAR(worst[0] / worst[1], 2.0, 0.3) << worst[0] << " at N = L, " << worst[1] << " at N = 2 L";
  EXPECT_NEAR(worst[1] / worst[2], 2.0, 0.3) << worst[1] << " at N = 2 L, " << worst[2] << " at N = 4 L";
  EXPECT_LT(worst[2], 3e-3);
}

// Closure A's angles are exchange-law parameters: its slope is theta_a - q Q/(gamma L) for a pure layer, so
// theta_up may exceed pi/2 while every column's slope is an angle; no steady state where v <= 0.
TEST(JointMixtureModel, ClosureADomain) {
  JointParams p = mixture(2.0, 1.2, 0.005);
  const std::vector<double> x = columns(kL);
  const JointModelProfiles m = joint_mixture_model(MixtureClosure::A, p, kL, kQ, 0.5, x, 1);
  for (double t : m.theta) {
    EXPECT_GT(t, 0);
    EXPECT_LT(t, 1.5707963267948966);
  }
  p.lambda = 1.0;  // v = v0 + lambda (theta - theta_up) < 0 near the wall
  EXPECT_THROW(joint_mixture_model(MixtureClosure::A, p, kL, kQ, 0.5, x, 1), OutsideModelDomain);
  p.lambda = 0;
  p.theta_up = 2.0;
  EXPECT_THROW(joint_mixture_model(MixtureClosure::B, p, kL, kQ, 0.5, x, 1), OutsideModelDomain);
}

JointFitData synthetic_mixture(MixtureClosure c, const JointParams& p, std::uint64_t seed) {
  JointFitData d;
  d.L = kL;
  d.Q = kQ;
  d.feed_up = 0.5;
  d.x = columns(kL);
  const JointModelProfiles m = joint_mixture_model(c, p, kL, kQ, 0.5, d.x, 1);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  for (std::size_t b = 0; b < d.x.size(); ++b) {
    auto add = [&](std::vector<double>& y, std::vector<double>& e, double v, double s) {
      e.push_back(s);
      y.push_back(v + s * z(rng));
    };
    add(d.R, d.R_err, m.R[b], 0.02 * m.R[b] + 1e-3);
    add(d.theta, d.theta_err, m.theta[b], 0.01);
    add(d.J, d.J_err, m.J[b], 0.02 * m.J[b] + 1e-3);
    add(d.f, d.f_err, m.f[b], 0.02);
    add(d.phi_dn, d.phi_dn_err, m.phi_dn[b], 0.03);
  }
  return d;
}

// The closures' round trip: each parameter within 2 sigma in at least 45 of 50 seeds (as above).
void expect_mixture_coverage(MixtureClosure c, int seeds, int need) {
  const JointParams p = mixture(1.0, 0.6, c == MixtureClosure::A ? 0.01 : 0.04, 0.05);
  JointParams start = p;
  start.lambda = 0.02;
  start.theta_up *= 1.05;
  start.theta_dn *= 0.95;
  start.gamma *= 0.7;
  start.v0 *= 1.2;
  start.q *= 0.9;
  JointFitOptions o;
  o.cells_per_column = 1;
  o.theta_stride = 1;
  std::map<std::string, int> inside;
  int fitted = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    const JointFit fit =
        fit_joint_mixture(synthetic_mixture(c, p, 500 + static_cast<std::uint64_t>(seed)), start, {c}, o);
    const JointFormFit& f = fit.forms.front();
    ASSERT_TRUE(f.ok) << f.note;
    if (!f.fit.ok()) continue;
    ++fitted;
    const std::map<std::string, double> want{
        {"theta_up", p.theta_up}, {"theta_dn", p.theta_dn}, {"gamma", p.gamma}, {"v0", p.v0}, {"q", p.q},
        {"lambda", p.lambda}};
    for (const std::string& name : f.fit.names) {
      const Measurement m = f.parameter(name);
      if (std::abs(m.value - want.at(name)) <= 2 * m.error) ++inside[name];
    }
  }
  EXPECT_GE(fitted, need) << to_string(c);
  EXPECT_EQ(inside.size(), 6u) << "a parameter never covered";
  for (const auto& [name, count] : inside)
    EXPECT_GE(count, need) << to_string(c) << " " << name << ": " << count << " of " << seeds;
}

TEST(JointFit, RecoversKnownParametersWithinTwoSigmaClosureA) {
  expect_mixture_coverage(MixtureClosure::A, 50, 45);
}
// 100 seeds: with the first 50, theta_dn was inside 44 times (P = 2.7 % for a correct fit, binomial); over
// 150 seeds every parameter was inside in at least 90 %. 90 of 100 fails a correct fit with P = 0.5 %.
TEST(JointFit, RecoversKnownParametersWithinTwoSigmaClosureB) {
  expect_mixture_coverage(MixtureClosure::B, 100, 90);
}

// One two-species fit, the members' covariance included (the round trips above are left out of the ASan
// run for their cost; this one runs there).
TEST(JointFit, OneMixtureFitWithMembers) {
  const JointParams p = mixture(1.0, 0.6, 0.04);
  JointFitData d = synthetic_mixture(MixtureClosure::B, p, 3);
  for (int m = 0; m < 8; ++m) {  // more members than parameters + 1: the sandwich's rank
    d.R_members.push_back(d.R);
    d.theta_members.push_back(d.theta);
    d.J_members.push_back(d.J);
    d.f_members.push_back(d.f);
    d.phi_dn_members.push_back(d.phi_dn);
    for (double* v : {&d.R_members.back()[10], &d.f_members.back()[20]}) *v *= 1 + 0.01 * (m - 3.5);
  }
  d.phi_dn_members[0][30] = std::nan("");  // a member without a deposit there
  JointFitOptions o;
  o.cells_per_column = 1;
  const JointFit fit = fit_joint_mixture(d, p, {MixtureClosure::B}, o);
  ASSERT_TRUE(fit.forms.front().ok) << fit.forms.front().note;
  EXPECT_EQ(fit.forms.front().errors_from.rfind("members' covariance (sandwich), 8 members", 0), 0u)
      << fit.forms.front().errors_from;
  EXPECT_EQ(fit.forms.front().model.f.size(), d.x.size());
  EXPECT_GT(fit.points_f, 0);
  EXPECT_GT(fit.points_phi, 0);
}

// With no more members than parameters the members' covariance is singular in some direction: the
// Jacobian's errors instead, and the fit says why.
TEST(JointFit, TooFewMembersForTheSandwich) {
  JointFitData d = synthetic(VelocityForm::conservative, truth(VelocityForm::conservative), 5, 5);
  JointFitOptions o;
  o.forms = {VelocityForm::conservative};
  o.cells_per_column = 1;
  const JointFit fit = fit_joint(d, truth(VelocityForm::conservative), o);
  ASSERT_TRUE(fit.forms.front().ok) << fit.forms.front().note;
  EXPECT_EQ(fit.forms.front().errors_from.rfind("Jacobian", 0), 0u) << fit.forms.front().errors_from;
  EXPECT_NE(fit.forms.front().errors_from.find("5 members: too few"), std::string::npos);
  d = synthetic(VelocityForm::conservative, truth(VelocityForm::conservative), 5, 6);
  EXPECT_EQ(fit_joint(d, truth(VelocityForm::conservative), o).forms.front().errors_from.rfind("members'", 0),
            0u);
}

TEST(JointFit, SelectsTheFormThatMadeTheData) {
  const JointParams p = truth(VelocityForm::paper);
  const JointFitData d = synthetic(VelocityForm::paper, p, 7, 0);
  JointFitOptions o;
  o.cells_per_column = 1;
  o.theta_stride = 1;
  JointParams start = p;
  start.lambda = 0.02;
  const JointFit fit = fit_joint(d, start, o);
  ASSERT_GE(fit.best, 0);
  EXPECT_EQ(fit.forms[static_cast<std::size_t>(fit.best)].form, VelocityForm::paper);
  EXPECT_GT(fit.solves, 0);
}

TEST(JointFit, TooFewPointsIsAnError) {
  JointFitData d = synthetic(VelocityForm::constant, truth(VelocityForm::constant), 1, 0);
  JointFitOptions o;
  o.lo = 0.5;
  o.hi = 0.51;
  EXPECT_THROW(fit_joint(d, truth(VelocityForm::constant), o), std::invalid_argument);
}

}  // namespace
}  // namespace silofill::compare
