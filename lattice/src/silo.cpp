#include "silofill/lattice/silo.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

namespace silofill::lattice {

namespace detail {
using StepFn = void (*)(Silo&);
StepFn select_step(bool gravity, bool collisions, bool friction, bool mixture,
                   bool erosion);  // silo_step.cpp
}  // namespace detail

namespace {
// Rows kept above the highest entry point; a particle that climbs past them is lost. An upward mover feels
// gravity with probability g per step, so climbing m rows has probability ~ (1 - g)^m: 20/g rows make a loss
// a ~1e-9 event per particle.
int headroom(double g) { return std::max(48, static_cast<int>(20.0 / std::max(g, 1e-3))); }

bool probability(double p) { return p >= 0.0 && p <= 1.0; }

void check_species_params(const LatticeParams& p) {
  if (!p.two_species) return;
  if (!(p.Q_up >= 0 && p.Q_dn >= 0 && std::abs(p.Q_up + p.Q_dn - p.Q) <= 1e-12 * std::max(1.0, p.Q)))
    throw std::invalid_argument("Silo: two species need Q_up, Q_dn >= 0 with Q_up + Q_dn = Q");
  for (const auto& row : friction_matrix(p))
    for (double mu : row)
      if (!probability(mu)) throw std::invalid_argument("Silo: every friction mu_ab must be a probability");
}

std::string counts(const char* what, std::int64_t injected, std::int64_t present, std::int64_t lost) {
  return std::string(what) + ": injected " + std::to_string(injected) + " != present " +
         std::to_string(present) + " + lost " + std::to_string(lost);
}
}  // namespace

Silo::Silo(const LatticeParams& params, std::uint32_t member)
    : rules_(params),
      member_(member),
      grid_(params.columns, params.drop_height + headroom(params.g)),
      top_(static_cast<std::size_t>(params.columns), 0) {
  if (params.columns < 2) throw std::invalid_argument("Silo: at least 2 columns");
  if (params.loose_steps < 1) throw std::invalid_argument("Silo: loose_steps must be at least 1");
  check_species_params(params);
  step_fn_ = detail::select_step(params.gravity_on, params.collisions_on, params.friction_on,
                                 params.two_species, params.erosion_on);
  if (params.two_species) deposits_.resize(params.columns);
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

void Silo::add_particles(NodeIndex n, std::uint8_t movers, std::uint8_t rest, std::uint8_t movers_up,
                         std::uint8_t rest_up) {
  if (!two_species() && (movers_up != 0 || rest_up != 0))
    throw std::invalid_argument("Silo::add_particles: species bits in a one-species silo");
  if ((movers_up & ~movers) != 0 || rest_up > rest)
    throw std::invalid_argument("Silo::add_particles: more up particles than particles");
  Node& node = grid_[n];
  const auto fresh = static_cast<std::uint8_t>(movers & ~node.movers);
  counters_.injected += std::popcount(static_cast<unsigned>(fresh)) + rest;
  counters_.injected_up += std::popcount(static_cast<unsigned>(fresh & movers_up)) + rest_up;
  node.movers = static_cast<std::uint8_t>(node.movers | movers);
  node.movers_up = static_cast<std::uint8_t>(node.movers_up | (fresh & movers_up));
  node.rest = static_cast<std::uint8_t>(node.rest + rest);
  node.rest_up = static_cast<std::uint8_t>(node.rest_up + rest_up);
  activate(n);
}

void Silo::grow_if_needed() {
  const int room = headroom(rules_.params.g);
  const int wanted = highest_top_ + rules_.params.drop_height + room;
  if (wanted > grid_.rows()) grid_.ensure_rows(wanted + room);  // grow in chunks
  const std::size_t size = static_cast<std::size_t>(grid_.index(-1, grid_.rows() + 1));
  if (two_species() && incoming_up_.size() != size) incoming_up_.resize(size, 0);
}

std::int64_t Silo::particles_present() const {
  std::int64_t total = 0;
  for (int j = 1; j <= grid_.rows(); ++j)
    for (int i = 0; i < grid_.columns(); ++i) total += grid_[grid_.index(i, j)].particles();
  return total;
}

std::int64_t Silo::particles_present_up() const {
  std::int64_t total = 0;
  for (int j = 1; j <= grid_.rows(); ++j)
    for (int i = 0; i < grid_.columns(); ++i) {
      const Node& node = grid_[grid_.index(i, j)];
      total += std::popcount(static_cast<unsigned>(node.movers_up)) + node.rest_up;
    }
  return total;
}

void Silo::check_conservation() const {
  const std::int64_t present = particles_present();
  const std::string where = "particle conservation violated at step " + std::to_string(step_) +
                            " of member " + std::to_string(member_) + ": ";
  if (present + counters_.lost != counters_.injected)
    throw std::runtime_error(where + counts("all", counters_.injected, present, counters_.lost));
  // A one-species silo must hold no up particle at all; a two-species one conserves each species.
  for (int j = 1; j <= grid_.rows(); ++j)
    for (int i = 0; i < grid_.columns(); ++i) {
      const Node& node = grid_[grid_.index(i, j)];
      if ((node.movers_up & ~node.movers) != 0 || node.rest_up > node.rest ||
          node.particles() > kNodeCapacity)
        throw std::runtime_error(where + "node (" + std::to_string(i) + ", " + std::to_string(j) +
                                 ") holds an impossible state");
    }
  const std::int64_t up = particles_present_up();
  if (up + counters_.lost_up != counters_.injected_up)
    throw std::runtime_error(where + counts("species up", counters_.injected_up, up, counters_.lost_up));
  const std::int64_t dn_injected = counters_.injected - counters_.injected_up;
  const std::int64_t dn_lost = counters_.lost - counters_.lost_up;
  if (present - up + dn_lost != dn_injected)
    throw std::runtime_error(where + counts("species dn", dn_injected, present - up, dn_lost));
}

}  // namespace silofill::lattice
