// An ensemble of independent members (physics.md §1.5): each member is a pure function of (params, member
// index) — its random numbers are keyed by seed, member, step and node — so members may run on any number
// of threads in any order and the combined result is the same, bit for bit.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <stdexcept>
#include <vector>

#include "silofill/lattice/observables.hpp"

namespace silofill::lattice {

struct Estimate {
  double mean = 0.0, err = 0.0;  // mean and standard error over the members
};

// Two species: per-species profiles, each a mean over the members with its standard error. R_dn = R - R_up
// and J_dn = J - J_up per member, v_a = J_a / R_a per member, Phi_a = deposited_a / deposited per member
// (columns where nothing became bulk during a member's window are left out of that column's mean).
struct SpeciesProfiles {
  std::vector<double> R_up, R_up_err, R_dn, R_dn_err, J_up, J_up_err, J_dn, J_dn_err;
  std::vector<double> v_up, v_up_err, v_dn, v_dn_err, phi_up, phi_up_err, phi_dn, phi_dn_err;
  // Segregation in one number each: Phi_dn pooled over the columns of the region next to the far wall
  // [0, L/4) and of the region next to the pouring wall [3L/4, L), and their difference per member
  // (far - near; > 0 when the slippery species gathers at the far wall).
  int near_first = 0, far_last = 0;
  Estimate phi_dn_far, phi_dn_near, phi_dn_rise;
};

struct EnsembleProfiles {
  std::vector<double> x;                                                         // column centres b + 1/2
  std::vector<double> h, h_err, theta, theta_err, R, R_err, J, J_err, v, v_err;  // mean and standard error
  std::vector<double> F, F_err;                 // free flight (zero unless flight_rows > 0)
  std::vector<double> JF, JF_err;               // the fliers' leftward flux (zero unless flight_rows > 0)
  std::vector<double> R_moving, R_moving_err;   // the movers among R's particles
  double theta_rep = 0.0, theta_rep_err = 0.0;  // slope angle of the outer region, radians
  int outer_first = 0, outer_last = 0;          // columns [first, last) of the outer region
  bool two_species = false;
  SpeciesProfiles species;  // two species only
  std::vector<MemberProfiles> members;
};

// `progress(done, total)` is called from worker threads after each member (may be empty). Member 0 keeps
// its final snapshot.
EnsembleProfiles run_ensemble(const LatticeParams& params, int threads,
                              const std::function<void(int, int)>& progress = {});

// Checkpoints and interruption (issue 8). `finished` has one slot per member: members already there (a
// resumed run) are not run again; every member that finishes is stored there and reported to
// `member_done` (called under a lock, so it may write a checkpoint of `finished`). Once `stop` is set no
// new member starts and the running ones are abandoned within kStopCheckSteps steps (observables.hpp);
// then run_members throws Interrupted. Since every member is
// a pure function of (params, index), a resumed ensemble equals an uninterrupted one bit for bit.
struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// `assigned` (may be empty: every member) names the members this process runs, when several processes
// share an ensemble (MPI, issue 9); the others are left empty in `finished` for the caller to fill.
struct EnsembleControl {
  std::vector<std::optional<MemberProfiles>> finished;
  std::function<void(int member)> member_done;
  const std::atomic<bool>* stop = nullptr;
  std::function<bool(int member)> assigned;
};
void run_members(const LatticeParams& params, int threads, EnsembleControl& control,
                 const std::function<void(int, int)>& progress = {});
// The ensemble profiles of a complete set of members (in member order).
EnsembleProfiles combine_members(const LatticeParams& params, std::vector<MemberProfiles> members);

// theta(x) of one member's h(x): arctan of a least-squares slope over `window` columns centred on x.
std::vector<double> windowed_angle(const std::vector<double>& h, int window);

// The region where theta_rep is measured: x in [0.5 L, 0.9 L), the upper part of the pile where the slope is
// constant (paper: "the slope at the upper part is almost constant"), away from the flattened inner region
// at the far wall (which reaches about 0.4 L on the lattice) and from the free flight next to the pouring
// wall.
void outer_region(int columns, int& first, int& last);

// Mean and standard error of the finite values among one number per member (NaN when there is none; the
// error is NaN for a single value).
Estimate estimate_of(const std::vector<double>& per_member);

// The same per column: per_member[m][b] -> mean[b], error[b].
void mean_and_error(const std::vector<std::vector<double>>& per_member, std::vector<double>& mean,
                    std::vector<double>& error);

// The two-species profiles of an ensemble's members (species_profiles.cpp).
SpeciesProfiles species_profiles_of(const std::vector<MemberProfiles>& members, int columns);

}  // namespace silofill::lattice
