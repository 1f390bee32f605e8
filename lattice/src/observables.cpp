#include "silofill/lattice/observables.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "silofill/lattice/silo.hpp"

namespace silofill::lattice {
namespace {

// Leftward velocity of channel k in halves: E, NE, NW, W, SW, SE.
constexpr int kLeftwardHalves[6] = {-2, -1, 1, 2, 1, -1};

}  // namespace

ProfileRecorder::ProfileRecorder(const LatticeParams& params) : params_(params) {
  const auto n = static_cast<std::size_t>(params.columns);
  out_.h.assign(n, 0.0);
  out_.R.assign(n, 0.0);
  out_.J.assign(n, 0.0);
}

void ProfileRecorder::observe(const Silo& silo) {
  const std::uint32_t step = silo.steps();
  if (out_.reach_step == 0 && silo.top()[0] > 0) out_.reach_step = step;
  if (out_.reach_step == 0 || step < 2 * out_.reach_step) return;
  const Grid& grid = silo.grid();
  if (!out_.steady) {
    out_.steady = true;
    out_.steady_step = step;
    next_sample_height_ = silo.mean_top();
  }
  ++out_.window_steps;
  double rolling_total = 0.0;
  for (NodeIndex n : silo.active()) {
    const Node& node = grid[n];
    const auto b = static_cast<std::size_t>(grid.column(n));
    const int rolling = node.mover_count() + (node.is(kBulk) ? 0 : node.rest);
    if (rolling == 0) continue;
    out_.R[b] += rolling;
    rolling_total += rolling;
    int halves = 0;
    for (int k = 0; k < 6; ++k)
      if (node.movers & (1u << k)) halves += kLeftwardHalves[k];
    out_.J[b] += 0.5 * halves;
  }
  rolling_sum_ += rolling_total;
  rolling_sum2_ += rolling_total * rolling_total;
  if (silo.mean_top() >= next_sample_height_) {
    next_sample_height_ += params_.sample_rows;
    const double mean = silo.mean_top();
    for (std::size_t b = 0; b < out_.h.size(); ++b) out_.h[b] += (silo.top()[b] - mean) * kRowHeight;
    ++out_.samples;
  }
}

MemberProfiles ProfileRecorder::finish(const Silo& silo) {
  MemberProfiles out = out_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t b = 0; b < out.h.size(); ++b) {
    out.h[b] = out.samples > 0 ? out.h[b] / out.samples : nan;
    out.R[b] = out.window_steps > 0 ? out.R[b] / static_cast<double>(out.window_steps) : nan;
    out.J[b] = out.window_steps > 0 ? out.J[b] / static_cast<double>(out.window_steps) : nan;
  }
  if (out.window_steps > 0) {
    const double n = static_cast<double>(out.window_steps);
    out.rolling_mean = rolling_sum_ / n;
    const double variance = std::max(0.0, rolling_sum2_ / n - out.rolling_mean * out.rolling_mean);
    out.rolling_cv = out.rolling_mean > 0 ? std::sqrt(variance) / out.rolling_mean : nan;
  }
  out.end_step = silo.steps();
  out.counters = silo.counters();
  out.present = silo.particles_present();
  out.final_mean_height_rows = silo.mean_top();
  return out;
}

MemberProfiles run_member(const LatticeParams& params, std::uint32_t member, bool keep_snapshot) {
  Silo silo(params, member);
  ProfileRecorder recorder(params);
  while (silo.counters().injected < params.particles) {
    silo.step();
    recorder.observe(silo);
  }
  silo.check_conservation();
  MemberProfiles out = recorder.finish(silo);
  if (keep_snapshot) out.snapshot = snapshot_cells(silo);
  return out;
}

std::vector<std::uint8_t> snapshot_cells(const Silo& silo) {
  const Grid& grid = silo.grid();
  int highest = 0;
  for (int j = 1; j <= grid.rows(); ++j)
    for (int i = 0; i < grid.columns(); ++i)
      if (grid[grid.index(i, j)].particles() > 0) highest = j;
  const int rows = std::min(grid.rows(), highest + 4);
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(rows) * static_cast<std::size_t>(grid.columns()),
                                  0);
  for (int j = 1; j <= rows; ++j)
    for (int i = 0; i < grid.columns(); ++i) {
      const Node& node = grid[grid.index(i, j)];
      std::uint8_t v = 0;
      if (node.movers)
        v = 2;
      else if (node.is(kBulk) && node.rest > 0)
        v = 1;
      else if (node.rest > 0)
        v = 3;
      cells[static_cast<std::size_t>((j - 1) * grid.columns() + i)] = v;
    }
  return cells;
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
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace silofill::lattice
