#include "silofill/lattice/observables.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {
namespace {

// Leftward velocity of channel k in halves: E, NE, NW, W, SW, SE.
constexpr int kLeftwardHalves[6] = {-2, -1, 1, 2, 1, -1};

int leftward_halves(std::uint8_t movers) {
  int halves = 0;
  for (int k = 0; k < 6; ++k)
    if (movers & (1u << k)) halves += kLeftwardHalves[k];
  return halves;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kQuietBins = 32;

void count_run(std::vector<std::int64_t>& bins, std::int64_t length) {
  if (length <= 0) return;
  const int bin =
      std::min(kQuietBins - 1, static_cast<int>(std::bit_width(static_cast<std::uint64_t>(length))) - 1);
  ++bins[static_cast<std::size_t>(bin)];
}

}  // namespace

ProfileRecorder::ProfileRecorder(const LatticeParams& params) : params_(params) {
  const auto n = static_cast<std::size_t>(params.columns);
  out_.h.assign(n, 0.0);
  out_.R.assign(n, 0.0);
  out_.J.assign(n, 0.0);
  out_.F.assign(n, 0.0);
  out_.JF.assign(n, 0.0);
  out_.R_moving.assign(n, 0.0);
  out_.quiet_runs.assign(kQuietBins, 0);
  if (params.two_species) {
    out_.R_up.assign(n, 0.0);
    out_.J_up.assign(n, 0.0);
  }
}

template <bool Mixture>
double ProfileRecorder::accumulate(const Silo& silo) {
  const Grid& grid = silo.grid();
  const std::vector<int>& top = silo.top();
  const int flight = params_.flight_rows;
  double rolling_total = 0.0;
  for (NodeIndex n : silo.active()) {
    const Node& node = grid[n];
    const int movers = node.mover_count();
    const int rolling = movers + (node.is(kBulk) ? 0 : node.rest);
    if (rolling == 0) continue;
    const auto b = static_cast<std::size_t>(grid.column(n));
    const double leftward = 0.5 * leftward_halves(node.movers);
    rolling_total += rolling;
    if (flight > 0 && grid.row(n) - top[b] > flight) {
      out_.F[b] += rolling;
      out_.JF[b] += leftward;
      continue;
    }
    out_.R[b] += rolling;
    out_.R_moving[b] += movers;
    out_.J[b] += leftward;
    if constexpr (Mixture) {
      out_.R_up[b] +=
          std::popcount(static_cast<unsigned>(node.movers_up)) + (node.is(kBulk) ? 0 : node.rest_up);
      out_.J_up[b] += 0.5 * leftward_halves(node.movers_up);
    }
  }
  return rolling_total;
}

bool ProfileRecorder::reached(const Silo& silo) const {
  const std::vector<int>& top = silo.top();
  if (params_.steady_from == SteadyFrom::touch) return top.front() > 0;
  return top.front() > 0 && 2 * top.front() >= top.back();
}

void ProfileRecorder::observe(const Silo& silo) {
  const std::uint32_t step = silo.steps();
  if (out_.reach_step == 0 && reached(silo)) out_.reach_step = step;
  if (out_.reach_step == 0 || step < static_cast<std::uint64_t>(params_.steady_after) * out_.reach_step)
    return;
  if (!out_.steady) {
    out_.steady = true;
    out_.steady_step = step;
    next_sample_height_ = silo.mean_top();
    counters_at_start_ = silo.counters();
    if (params_.two_species) {
      deposited_at_start_ = silo.deposits().total;
      deposited_up_at_start_ = silo.deposits().up;
    }
  }
  ++out_.window_steps;
  const double rolling_total = params_.two_species ? accumulate<true>(silo) : accumulate<false>(silo);
  rolling_sum_ += rolling_total;
  rolling_sum2_ += rolling_total * rolling_total;
  if (rolling_total == 0) {
    ++out_.quiet_steps;
    ++quiet_run_;
  } else {
    count_run(out_.quiet_runs, quiet_run_);
    quiet_run_ = 0;
  }
  if (silo.mean_top() >= next_sample_height_) {
    next_sample_height_ += params_.sample_rows;
    const double mean = silo.mean_top();
    for (std::size_t b = 0; b < out_.h.size(); ++b) out_.h[b] += (silo.top()[b] - mean) * kRowHeight;
    ++out_.samples;
  }
}

MemberProfiles ProfileRecorder::finish(const Silo& silo) {
  count_run(out_.quiet_runs, quiet_run_);  // a run still open at the end
  quiet_run_ = 0;
  MemberProfiles out = out_;
  const double steps = static_cast<double>(out.window_steps);
  auto per_step = [&](std::vector<double>& v) {
    for (double& x : v) x = out.window_steps > 0 ? x / steps : kNaN;
  };
  for (double& x : out.h) x = out.samples > 0 ? x / out.samples : kNaN;
  per_step(out.R);
  per_step(out.J);
  per_step(out.F);
  per_step(out.JF);
  per_step(out.R_moving);
  per_step(out.R_up);
  per_step(out.J_up);
  if (params_.two_species) {
    const Deposits& d = silo.deposits();
    out.deposited.assign(d.total.size(), 0);
    out.deposited_up.assign(d.up.size(), 0);
    if (out.steady)
      for (std::size_t b = 0; b < d.total.size(); ++b) {
        out.deposited[b] = d.total[b] - deposited_at_start_[b];
        out.deposited_up[b] = d.up[b] - deposited_up_at_start_[b];
      }
  }
  if (out.window_steps > 0) {
    out.rolling_mean = rolling_sum_ / steps;
    const double variance = std::max(0.0, rolling_sum2_ / steps - out.rolling_mean * out.rolling_mean);
    out.rolling_cv = out.rolling_mean > 0 ? std::sqrt(variance) / out.rolling_mean : kNaN;
  }
  out.end_step = silo.steps();
  out.counters = silo.counters();
  if (out.steady) out.window_counters = silo.counters() - counters_at_start_;
  out.present = silo.particles_present();
  out.present_up = silo.particles_present_up();
  out.final_mean_height_rows = silo.mean_top();
  return out;
}

MemberProfiles run_member(const LatticeParams& params, std::uint32_t member, bool keep_snapshot,
                          const std::atomic<bool>* stop) {
  Silo silo(params, member);
  ProfileRecorder recorder(params);
  // A member that stops taking grains (the entry slot stays taken: a silo full to the top, or a pile that
  // erosion keeps fluid) would never end; it is stopped with a message instead. The bound is far above the
  // longest wait of a filling silo (1/Q steps on average).
  const std::uint64_t stall_bound =
      static_cast<std::uint64_t>(std::min(1e12, 200'000.0 + 1000.0 / std::max(params.Q, 1e-12)));
  std::int64_t last_injected = 0;
  std::uint64_t since_last = 0;
  while (silo.counters().injected < params.particles) {
    silo.step();
    recorder.observe(silo);
    if (stop && silo.steps() % kStopCheckSteps == 0 && stop->load(std::memory_order_relaxed))
      throw MemberAbandoned("member " + std::to_string(member) + " abandoned at step " +
                            std::to_string(silo.steps()));
    if (silo.counters().injected != last_injected) {
      last_injected = silo.counters().injected;
      since_last = 0;
    } else if (++since_last > stall_bound) {
      throw std::runtime_error(
          "member " + std::to_string(member) + " makes no progress: no grain has entered for " +
          std::to_string(stall_bound) + " steps (" + std::to_string(last_injected) + " of " +
          std::to_string(params.particles) +
          " fed; the entry slot stays taken — a silo full to the top, or a pile that does not "
          "hold, e.g. erosion that keeps it fluid)");
    }
  }
  silo.check_conservation();
  MemberProfiles out = recorder.finish(silo);
  if (keep_snapshot) {
    out.snapshot = snapshot_cells(silo);
    if (params.two_species) out.species_snapshot = species_snapshot_cells(silo);
  }
  return out;
}

double fitted_slope(const std::vector<double>& h, int first, int last) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (int b = first; b < last; ++b) {
    if (b < 0 || b >= static_cast<int>(h.size()) || !std::isfinite(h[static_cast<std::size_t>(b)])) continue;
    const double x = b + 0.5, y = h[static_cast<std::size_t>(b)];
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  if (n < 2) return kNaN;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

double deposited_up_fraction(const MemberProfiles& m, int first, int last) {
  std::int64_t all = 0, up = 0;
  for (int b = std::max(first, 0); b < last && b < static_cast<int>(m.deposited.size()); ++b) {
    all += m.deposited[static_cast<std::size_t>(b)];
    up += m.deposited_up[static_cast<std::size_t>(b)];
  }
  return all > 0 ? static_cast<double>(up) / static_cast<double>(all) : kNaN;
}

}  // namespace silofill::lattice
