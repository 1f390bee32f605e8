// What the lattice measures (physics.md §1.5), one member at a time, the way the paper does:
//   - steady state: the pile has reached the far wall (a bulk node in column 0) at step t_reach, and the step
//     is at least steady_after x t_reach (default 2: one more rise time); profiles are recorded from then on;
//   - h(x): each time the mean pile height has grown `sample_rows` rows, the column tops (highest bulk row,
//     in lattice constants: rows x sqrt(3)/2) minus their mean — the co-moving frame — are added to the
//     sample average;
//   - R(x): non-bulk particles (movers and unsupported rest particles) in column x, averaged over every
//     step of the window; J(x): their net leftward velocity sum (W = +1, NW/SW = +1/2, E = -1, NE/SE = -1/2),
//     so that v(x) = J/R is the mean leftward rolling velocity. With flight_rows > 0 a particle more than
//     flight_rows rows above its column's top is in free flight: counted in F(x), left out of R, J (and
//     R_up, J_up), so that R is the rolling layer of the theory alone; JF(x) is the fliers' leftward
//     velocity sum, measured as J is, so that J + JF is the leftward flux of every non-bulk particle;
//   - R_moving(x): the movers alone among the particles R counts (its unsupported rest particles left
//     out), so that v_moving = J/R_moving is the mean leftward velocity of the grains that move;
//   - intermittency: the steps of the window in which the silo holds no non-static particle at all, and the
//     lengths of the runs of such quiet steps (log2 bins).
//   - two species: R_up(x) and J_up(x) the same for the up particles (dn = all - up), and the grains that
//     became bulk in column x during the window, in all and up (Phi_up(x) = deposited_up / deposited).
// Column b holds nodes (b, j) of both row parities and sits at x = b + 1/2 (x = 0: far wall, x = L: pouring).
#pragma once

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "silofill/lattice/lattice_params.hpp"
#include "silofill/lattice/rules.hpp"
#include "silofill/lattice/snapshot.hpp"

namespace silofill::lattice {

class Silo;

struct MemberProfiles {
  std::vector<double> h;   // co-moving height, lattice constants, mean over columns subtracted
  std::vector<double> R;   // rolling particles per column
  std::vector<double> J;   // leftward velocity sum per column
  std::vector<double> F;   // particles in free flight per column (zero unless flight_rows > 0)
  std::vector<double> JF;  // the free-flight particles' leftward velocity sum (zero unless flight_rows > 0)
  std::vector<double> R_moving;  // the movers among the particles of R (its rest particles left out)
  // Two species only (empty otherwise): the up part of R and J, and what became bulk during the window.
  std::vector<double> R_up, J_up;
  std::vector<std::int64_t> deposited, deposited_up;
  int samples = 0;
  std::int64_t window_steps = 0;
  // All non-bulk particles of the silo, per step of the window: mean and coefficient of variation. A large
  // variation is intermittent (avalanche) growth.
  double rolling_mean = 0.0, rolling_cv = 0.0;
  // Quiet steps of the window (no non-static particle in the silo) and the quiet runs' lengths: entry k
  // counts the runs of length in [2^k, 2^(k+1)).
  std::int64_t quiet_steps = 0;
  std::vector<std::int64_t> quiet_runs;
  std::uint32_t reach_step = 0;   // the pile first touched the far wall (0: never)
  std::uint32_t steady_step = 0;  // the window starts (0: never steady)
  std::uint32_t end_step = 0;
  bool steady = false;
  Counters counters;         // the whole run
  Counters window_counters;  // the steady window's events (all zero when never steady)
  std::int64_t present = 0, present_up = 0;
  double final_mean_height_rows = 0.0;
  // The final state, when asked for (snapshot.hpp): node categories, and for two species the majority.
  std::vector<std::uint8_t> snapshot, species_snapshot;
};

class ProfileRecorder {
 public:
  explicit ProfileRecorder(const LatticeParams& params);
  void observe(const Silo& silo);  // after every step
  MemberProfiles finish(const Silo& silo);

 private:
  template <bool Mixture>
  double accumulate(const Silo& silo);  // adds this step's profiles (R, J, F, ...); returns all rolling

  LatticeParams params_;
  MemberProfiles out_;
  bool reached(const Silo& silo) const;  // the pile has reached the far wall (SteadyFrom)

  double next_sample_height_ = 0.0;
  std::int64_t quiet_run_ = 0;
  double rolling_sum_ = 0.0, rolling_sum2_ = 0.0;
  std::vector<std::int64_t> deposited_at_start_, deposited_up_at_start_;
  Counters counters_at_start_;
};

// Fills one silo to params.particles fed particles and returns its profiles. Checks particle conservation
// (in all and per species) at the end: throws std::runtime_error with the counts on a mismatch. When `stop`
// is set the member is abandoned within kStopCheckSteps steps: MemberAbandoned (its profiles are lost; a
// member is a pure function of its index, so running it again gives the same).
struct MemberAbandoned : std::runtime_error {
  using std::runtime_error::runtime_error;
};
inline constexpr std::uint32_t kStopCheckSteps = 4096;
MemberProfiles run_member(const LatticeParams& params, std::uint32_t member, bool keep_snapshot = false,
                          const std::atomic<bool>* stop = nullptr);

// Slope dh/dx of a least-squares line through h over the columns [first, last) (x = b + 1/2).
double fitted_slope(const std::vector<double>& h, int first, int last);

// Two species: the up fraction of what became bulk in columns [first, last) during one member's window
// (NaN if nothing did).
double deposited_up_fraction(const MemberProfiles& m, int first, int last);

}  // namespace silofill::lattice
