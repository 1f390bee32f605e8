#include "silofill/lattice/ensemble.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace silofill::lattice {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

void mean_and_error(const std::vector<std::vector<double>>& per_member, std::vector<double>& mean,
                    std::vector<double>& error) {
  const std::size_t n = per_member.empty() ? 0 : per_member.front().size();
  mean.assign(n, kNaN);
  error.assign(n, kNaN);
  for (std::size_t b = 0; b < n; ++b) {
    double sum = 0, sum2 = 0;
    int count = 0;
    for (const auto& m : per_member)
      if (std::isfinite(m[b])) {
        sum += m[b];
        sum2 += m[b] * m[b];
        ++count;
      }
    if (count == 0) continue;
    mean[b] = sum / count;
    if (count > 1) error[b] = std::sqrt(std::max(0.0, (sum2 - sum * sum / count) / (count - 1)) / count);
  }
}

Estimate estimate_of(const std::vector<double>& per_member) {
  std::vector<std::vector<double>> one_column;  // [member][0]
  for (double v : per_member) one_column.push_back({v});
  std::vector<double> mean, error;
  mean_and_error(one_column, mean, error);
  if (mean.empty()) return {kNaN, kNaN};
  return {mean[0], error[0]};
}

void outer_region(int columns, int& first, int& last) {
  first = static_cast<int>(std::floor(0.5 * columns));
  last = static_cast<int>(std::floor(0.9 * columns));
}

std::vector<double> windowed_angle(const std::vector<double>& h, int window) {
  const int n = static_cast<int>(h.size()), half = std::max(1, window / 2);
  std::vector<double> theta(h.size(), kNaN);
  for (int b = 0; b < n; ++b) {
    const int first = std::max(0, b - half), last = std::min(n, b + half + 1);
    theta[static_cast<std::size_t>(b)] = std::atan(fitted_slope(h, first, last));
  }
  return theta;
}

void run_members(const LatticeParams& params, int threads, EnsembleControl& control,
                 const std::function<void(int, int)>& progress) {
  const int members = params.members;
  control.finished.resize(static_cast<std::size_t>(members));
  std::vector<int> todo;
  auto mine = [&](int m) { return !control.assigned || control.assigned(m); };
  int already = 0;
  for (int m = 0; m < members; ++m) {
    if (!mine(m)) continue;
    if (control.finished[static_cast<std::size_t>(m)])
      ++already;
    else
      todo.push_back(m);
  }
  const int total = already + static_cast<int>(todo.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{already};
  std::exception_ptr failure;
  std::mutex mutex;  // guards failure, control.finished and member_done
  auto stopped = [&] { return control.stop && control.stop->load(); };
  auto worker = [&] {
    for (std::size_t k = next++; k < todo.size() && !stopped(); k = next++) {
      const int m = todo[k];
      try {
        MemberProfiles result = run_member(params, static_cast<std::uint32_t>(m), m == 0, control.stop);
        std::lock_guard lock(mutex);
        control.finished[static_cast<std::size_t>(m)] = std::move(result);
        if (control.member_done) control.member_done(m);
      } catch (const MemberAbandoned&) {
        continue;  // stopped part-way: not finished, run again on resume
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
      }
      const int finished = ++done;
      if (progress) progress(finished, total);
    }
  };
  std::vector<std::thread> pool;
  const int workers = std::max(1, std::min(threads, static_cast<int>(todo.size())));
  for (int t = 0; t < workers && !todo.empty(); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  for (int m = 0; m < members; ++m)
    if (mine(m) && !control.finished[static_cast<std::size_t>(m)])
      throw Interrupted("interrupted: " + std::to_string(done.load()) + " of " + std::to_string(total) +
                        " members finished");
}

EnsembleProfiles run_ensemble(const LatticeParams& params, int threads,
                              const std::function<void(int, int)>& progress) {
  EnsembleControl control;
  run_members(params, threads, control, progress);
  std::vector<MemberProfiles> members;
  for (auto& m : control.finished) members.push_back(std::move(*m));
  return combine_members(params, std::move(members));
}

EnsembleProfiles combine_members(const LatticeParams& params, std::vector<MemberProfiles> members) {
  if (static_cast<int>(members.size()) != params.members)
    throw std::invalid_argument("combine_members: " + std::to_string(members.size()) +
                                " members for an ensemble of " + std::to_string(params.members));
  EnsembleProfiles out;
  out.members = std::move(members);
  const auto columns = static_cast<std::size_t>(params.columns);
  for (std::size_t b = 0; b < columns; ++b) out.x.push_back(static_cast<double>(b) + 0.5);
  outer_region(params.columns, out.outer_first, out.outer_last);
  std::vector<std::vector<double>> h, theta, R, J, v, F, JF, R_moving;
  std::vector<std::vector<double>> theta_rep(1);
  for (const MemberProfiles& m : out.members) {
    h.push_back(m.h);
    theta.push_back(windowed_angle(m.h, params.slope_window));
    R.push_back(m.R);
    J.push_back(m.J);
    F.push_back(m.F);
    JF.push_back(m.JF);
    R_moving.push_back(m.R_moving);
    std::vector<double> velocity(columns, kNaN);
    for (std::size_t b = 0; b < columns; ++b)
      if (m.R[b] > 0) velocity[b] = m.J[b] / m.R[b];
    v.push_back(velocity);
    theta_rep.front().push_back(std::atan(fitted_slope(m.h, out.outer_first, out.outer_last)));
  }
  mean_and_error(h, out.h, out.h_err);
  mean_and_error(theta, out.theta, out.theta_err);
  mean_and_error(R, out.R, out.R_err);
  mean_and_error(J, out.J, out.J_err);
  mean_and_error(F, out.F, out.F_err);
  mean_and_error(JF, out.JF, out.JF_err);
  mean_and_error(R_moving, out.R_moving, out.R_moving_err);
  mean_and_error(v, out.v, out.v_err);
  const Estimate rep = estimate_of(theta_rep.front());
  out.theta_rep = rep.mean;
  out.theta_rep_err = rep.err;
  out.two_species = params.two_species;
  if (params.two_species) out.species = species_profiles_of(out.members, params.columns);
  return out;
}

}  // namespace silofill::lattice
