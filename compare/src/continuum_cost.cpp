#include "silofill/compare/continuum_cost.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "silofill/continuum/pde/profiles.hpp"
#include "silofill/continuum/pde/steady.hpp"

namespace silofill::compare {
namespace {

namespace pde = continuum::pde;

struct AtLattice {
  std::vector<double> R, theta;
};

// The profiles interpolated to the lattice's comparison points (x beyond the profile's points: skipped,
// as NaN).
AtLattice at_lattice_points(const pde::PdeProfiles& pr, double L) {
  AtLattice a;
  std::size_t k = 1;
  for (double x = 0.05 * L + 1.0 / 3.0; x < L; x += 1.0) {
    while (k + 1 < pr.x.size() && pr.x[k] < x) ++k;
    if (pr.x.size() < 2 || x < pr.x[k - 1] || x > pr.x[k]) {
      a.R.push_back(std::nan(""));
      a.theta.push_back(std::nan(""));
      continue;
    }
    const double w = (x - pr.x[k - 1]) / (pr.x[k] - pr.x[k - 1]);
    a.R.push_back((1 - w) * pr.R[k - 1] + w * pr.R[k]);
    a.theta.push_back((1 - w) * pr.theta[k - 1] + w * pr.theta[k]);
  }
  return a;
}

struct Solved {
  AtLattice at;
  double seconds = 0;
};

// The steps each solve of the study may take: kCostStepBudget, or the scene's budget if smaller.
long step_budget(const pde::PdeParams& p) {
  return p.max_steps > 0 ? std::min(p.max_steps, kCostStepBudget) : kCostStepBudget;
}

Solved solve(const continuum::TheoryParams& theory, pde::PdeParams p, int N, int repeats) {
  p.N = N;
  p.method = pde::Method::newton;
  p.max_steps = step_budget(p);
  std::vector<double> times;
  Solved s;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const pde::SteadyResult r = pde::solve_steady(theory, p);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (!r.run.steady) throw std::runtime_error(fmt::format("N = {}: not steady", N));
    if (i == 0) s.at = at_lattice_points(pde::profiles(r.run.problem, r.run.y), theory.L);
  }
  std::sort(times.begin(), times.end());
  s.seconds = times[times.size() / 2];
  return s;
}

}  // namespace

ContinuumCost continuum_cost(const continuum::TheoryParams& theory,
                             const continuum::pde::PdeParams& pde_params, int repeats) {
  if (repeats < 1) throw std::invalid_argument("continuum_cost: repeats < 1");
  const int N0 = pde_params.N;
  ContinuumCost out;
  out.reference_N = 8 * N0;
  Solved ref;
  try {
    ref = solve(theory, pde_params, out.reference_N, 1);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("N = {}: {} (the study gives each grid at most {} steps)",
                                         out.reference_N, e.what(), step_budget(pde_params)));
  }
  double scale = 0;
  for (double t : ref.at.theta)
    if (std::isfinite(t)) scale = std::max(scale, std::abs(t));
  for (const int N : {N0 / 8, N0 / 4, N0 / 2, N0, 2 * N0}) {
    if (N < 8) continue;
    try {
      const Solved s = solve(theory, pde_params, N, repeats);
      double e = 0;
      for (std::size_t j = 0; j < ref.at.R.size() && j < s.at.R.size(); ++j) {
        if (!std::isfinite(ref.at.R[j]) || !std::isfinite(s.at.R[j]) || !(ref.at.R[j] > 0)) continue;
        e = std::max(
            {e, std::abs(s.at.R[j] / ref.at.R[j] - 1), std::abs(s.at.theta[j] - ref.at.theta[j]) / scale});
      }
      out.points.push_back({N, s.seconds, e, N == N0});
    } catch (const std::exception& ex) {
      out.notes.push_back(fmt::format("N = {}: {}", N, ex.what()));
    }
  }
  return out;
}

}  // namespace silofill::compare
