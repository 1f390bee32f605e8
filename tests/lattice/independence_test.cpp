// Different ensemble members are statistically independent (issue 8): first the random streams that
// drive them (keyed by seed, member, step, node, purpose), then the members' own observables.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "silofill/lattice/ensemble.hpp"
#include "silofill/lattice/random.hpp"

namespace silofill::lattice {
namespace {

// Draws of member m and member m + 1 at the same (step, node, purpose), for many steps and nodes: the
// joint 8 x 8 histogram of their top 3 bits has chi^2 with 63 dof (mean 63, sd 11.2); 63 + 5 sd = 119
// fails one correct stream in ~1e6 and any dependence that moves a cell by 10% of its 1560 counts. The
// correlation of the uniform draws has sd 1/sqrt(n) = 0.0032; 5 sd = 0.016.
TEST(Independence, AdjacentMembersDrawIndependentStreams) {
  for (std::uint32_t m : {0u, 1u, 7u, 1000u}) {
    std::array<double, 64> cells{};
    double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
    int n = 0;
    for (std::uint32_t step = 0; step < 1000; ++step)
      for (std::uint32_t node = 0; node < 100; ++node) {
        RandomStream a(1, m, step, node, Purpose::node_update), b(1, m + 1, step, node, Purpose::node_update);
        const std::uint32_t x = a.next(), y = b.next();
        cells[(x >> 29) * 8 + (y >> 29)] += 1;
        const double u = x / 4294967296.0 - 0.5, v = y / 4294967296.0 - 0.5;
        sxy += u * v, sx += u, sy += v, sxx += u * u, syy += v * v;
        ++n;
      }
    const double expected = n / 64.0;
    double chi2 = 0;
    for (double c : cells) chi2 += (c - expected) * (c - expected) / expected;
    const double corr = (sxy - sx * sy / n) / std::sqrt((sxx - sx * sx / n) * (syy - sy * sy / n));
    EXPECT_LT(chi2, 119.0) << "member " << m;
    EXPECT_LT(std::abs(corr), 0.016) << "member " << m;
  }
}

// The members' results: the angle of repose of each of 24 members of a small silo. Independent members
// give a lag-1 autocorrelation of the sequence with mean -1/n and sd ~ 1/sqrt(n) = 0.2; |rho| < 0.8 is
// 4 sd (a member that copied its neighbour's randomness would give rho near 1).
TEST(Independence, MembersResultsAreUncorrelated) {
  LatticeParams p;
  p.columns = 30;
  p.particles = 2000;
  p.members = 24;
  const EnsembleProfiles e = run_ensemble(p, 2);
  std::vector<double> theta;
  for (const MemberProfiles& m : e.members)
    theta.push_back(std::atan(fitted_slope(m.h, e.outer_first, e.outer_last)));
  double mean = 0;
  for (double t : theta) mean += t / static_cast<double>(theta.size());
  double num = 0, den = 0;
  for (std::size_t k = 0; k < theta.size(); ++k) {
    den += (theta[k] - mean) * (theta[k] - mean);
    if (k + 1 < theta.size()) num += (theta[k] - mean) * (theta[k + 1] - mean);
  }
  ASSERT_GT(den, 0.0);  // the members differ at all
  EXPECT_LT(std::abs(num / den), 0.8);
}

}  // namespace
}  // namespace silofill::lattice
