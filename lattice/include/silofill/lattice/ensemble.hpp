// An ensemble of independent members (physics.md §1.5): each member is a pure function of (params, member
// index) — its random numbers are keyed by seed, member, step and node — so members may run on any number
// of threads in any order and the combined result is the same, bit for bit.
#pragma once

#include <functional>
#include <vector>

#include "silofill/lattice/observables.hpp"

namespace silofill::lattice {

struct EnsembleProfiles {
  std::vector<double> x;                                                         // column centres b + 1/2
  std::vector<double> h, h_err, theta, theta_err, R, R_err, J, J_err, v, v_err;  // mean and standard error
  double theta_rep = 0.0, theta_rep_err = 0.0;  // slope angle of the outer region, radians
  int outer_first = 0, outer_last = 0;          // columns [first, last) of the outer region
  std::vector<MemberProfiles> members;
};

// `progress(done, total)` is called from worker threads after each member (may be empty). Member 0 keeps
// its final snapshot.
EnsembleProfiles run_ensemble(const LatticeParams& params, int threads,
                              const std::function<void(int, int)>& progress = {});

// theta(x) of one member's h(x): arctan of a least-squares slope over `window` columns centred on x.
std::vector<double> windowed_angle(const std::vector<double>& h, int window);

// The region where theta_rep is measured: x in [0.5 L, 0.9 L), the upper part of the pile where the slope is
// constant (paper: "the slope at the upper part is almost constant"), away from the flattened inner region
// at the far wall (which reaches about 0.4 L on the lattice) and from the free flight next to the pouring
// wall.
void outer_region(int columns, int& first, int& last);

}  // namespace silofill::lattice
