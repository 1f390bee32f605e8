// A check shared by the silo tests: the record of what became bulk (two species) is every bulk particle of
// the silo, in all and of species up.
#pragma once

#include <gtest/gtest.h>

#include <numeric>
#include <string>

#include "silofill/lattice/silo.hpp"

namespace silofill::lattice::testing {

inline void expect_deposits_are_the_bulk(const Silo& s, const std::string& label) {
  std::int64_t bulk = 0, bulk_up = 0;
  const Grid& g = s.grid();
  for (int j = 1; j <= g.rows(); ++j)
    for (int i = 0; i < g.columns(); ++i)
      if (const Node& n = g[g.index(i, j)]; n.is(kBulk)) {
        bulk += n.rest;
        bulk_up += n.rest_up;
      }
  const Deposits& d = s.deposits();
  EXPECT_EQ(std::accumulate(d.total.begin(), d.total.end(), std::int64_t{0}), bulk) << label;
  EXPECT_EQ(std::accumulate(d.up.begin(), d.up.end(), std::int64_t{0}), bulk_up) << label;
}

}  // namespace silofill::lattice::testing
