#include "silofill/continuum/pde/stratigraphy.hpp"

#include <algorithm>

namespace silofill::continuum::pde {

Stratigraphy::Stratigraphy(const Problem& p)
    : cells_(static_cast<std::size_t>(p.N)), resolution_(0.1 * p.active_layer) {}

void Stratigraphy::record(const Problem& p, double t0, const std::vector<double>& y0, double t1,
                          const std::vector<double>& y1) {
  const double rate = p.Q / p.L;
  for (int i = 0; i < p.N; ++i) {
    const auto h = static_cast<std::size_t>(p.h_index(i)), S = static_cast<std::size_t>(p.S_index(i));
    const double top0 = y0[h] + rate * t0, top1 = y1[h] + rate * t1;
    const double dz = top1 - top0;
    std::vector<Layer>& layers = cells_[static_cast<std::size_t>(i)];
    if (dz > 0) {
      const double phi = std::clamp((y1[S] - y0[S]) / dz, 0.0, 1.0);
      const double bottom_of_top = layers.size() > 1 ? layers[layers.size() - 2].top : 0.0;
      if (!layers.empty() && layers.back().top - bottom_of_top < resolution_) {
        Layer& l = layers.back();
        // A layer of no thickness (its top at or below the layer under it, or below the floor at 0 after
        // the pile eroded under it) carries no mass: the deposit replaces its composition. Mixing with
        // its negative "thickness" gave 0/0 (a NaN up fraction in continuum-matrix.toml's checkpoint).
        const double old = std::max(0.0, l.top - bottom_of_top);
        l.phi_up = old > 0 ? (l.phi_up * old + phi * dz) / (old + dz) : phi;
        l.top = top1;
      } else {
        layers.push_back({top1, phi});
      }
    } else if (dz < 0) {
      while (!layers.empty() && (layers.size() > 1 ? layers[layers.size() - 2].top : 0.0) >= top1)
        layers.pop_back();
      if (!layers.empty()) layers.back().top = std::min(layers.back().top, top1);
    }
  }
}

double Stratigraphy::top_phi(int i, double fallback) const {
  const std::vector<Layer>& layers = cells_[static_cast<std::size_t>(i)];
  return layers.empty() ? fallback : layers.back().phi_up;
}

}  // namespace silofill::continuum::pde
