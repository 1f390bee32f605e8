#include "silofill/lattice/silo.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <string>

namespace silofill::lattice {

namespace detail {
using StepFn = void (*)(Silo&);
StepFn select_step(bool gravity, bool collisions, bool friction);  // silo_step.cpp
}  // namespace detail

namespace {
// Rows kept above the highest entry point; a particle that climbs past them is lost. An upward mover feels
// gravity with probability g per step, so climbing m rows has probability ~ (1 - g)^m: 20/g rows make a loss
// a ~1e-9 event per particle.
int headroom(double g) { return std::max(48, static_cast<int>(20.0 / std::max(g, 1e-3))); }
}  // namespace

Silo::Silo(const LatticeParams& params, std::uint32_t member)
    : rules_(params),
      member_(member),
      grid_(params.columns, params.drop_height + headroom(params.g)),
      top_(static_cast<std::size_t>(params.columns), 0) {
  if (params.columns < 2) throw std::invalid_argument("Silo: at least 2 columns");
  step_fn_ = detail::select_step(params.gravity_on, params.collisions_on, params.friction_on);
  grow_if_needed();
}

void Silo::step() {
  step_fn_(*this);
  ++step_;
#ifndef NDEBUG
  check_conservation();
#endif
}

void Silo::activate(NodeIndex n) {
  Node& node = grid_[n];
  if (node.is(kActive)) return;
  node.flags = static_cast<std::uint8_t>(node.flags | kActive);
  active_.push_back(n);
}

void Silo::add_particles(NodeIndex n, std::uint8_t movers, std::uint8_t rest) {
  Node& node = grid_[n];
  counters_.injected += std::popcount(static_cast<unsigned>(movers & ~node.movers)) + rest;
  node.movers = static_cast<std::uint8_t>(node.movers | movers);
  node.rest = static_cast<std::uint8_t>(node.rest + rest);
  activate(n);
}

void Silo::grow_if_needed() {
  const int room = headroom(rules_.params.g);
  const int wanted = highest_top_ + rules_.params.drop_height + room;
  if (wanted > grid_.rows()) grid_.ensure_rows(wanted + room);  // grow in chunks
  const std::size_t size = static_cast<std::size_t>(grid_.index(-1, grid_.rows() + 1));
  if (incoming_.size() != size) {
    incoming_.resize(size, 0);
    incoming_up_.resize(size, 0);
    arrivals_.resize(size, 0);
  }
}

std::int64_t Silo::particles_present() const {
  std::int64_t total = 0;
  for (int j = 1; j <= grid_.rows(); ++j)
    for (int i = 0; i < grid_.columns(); ++i) total += grid_[grid_.index(i, j)].particles();
  return total;
}

void Silo::check_conservation() const {
  const std::int64_t present = particles_present();
  if (present + counters_.lost != counters_.injected)
    throw std::runtime_error("particle conservation violated at step " + std::to_string(step_) +
                             " of member " + std::to_string(member_) + ": injected " +
                             std::to_string(counters_.injected) + " != present " + std::to_string(present) +
                             " + lost " + std::to_string(counters_.lost));
}

}  // namespace silofill::lattice
