// The stratigraphy Phi(x, height) of the matrix closure (physics.md §2.3, §3 case 11): per cell, the layers
// of the pile below the active surface layer, each with its up fraction. After every integrator step the
// pile below grows by what the active layer passed down (its composition from the exact per-species
// bookkeeping S, matrix_exchange.cpp) or loses its top to erosion; the composition of the new top is what
// the next step's erosion takes (Problem::buried_phi). Heights are absolute (h, not the co-moving y_h).
// Layers thinner than a tenth of the active layer are merged into the one below (mass-weighted): the
// active layer mixes over its thickness anyway, and memory stays bounded by height / (delta / 10).
#pragma once

#include <vector>

#include "silofill/continuum/pde/problem.hpp"

namespace silofill::continuum::pde {

struct Layer {
  double top = 0;     // absolute height of the layer's top; its bottom is the top of the layer below (or 0)
  double phi_up = 0;  // up fraction
};

class Stratigraphy {
 public:
  Stratigraphy() = default;
  explicit Stratigraphy(const Problem& p);
  // One integrator step from (t0, y0) to (t1, y1): deposit or erode every cell.
  void record(const Problem& p, double t0, const std::vector<double>& y0, double t1,
              const std::vector<double>& y1);
  // Up fraction of the top layer of cell i; fallback when the cell has no layer (the floor).
  double top_phi(int i, double fallback) const;
  const std::vector<std::vector<Layer>>& cells() const { return cells_; }
  // A given history (tests, and a run that continues another): layers of cell i from the bottom up.
  void set_layers(int i, std::vector<Layer> layers) { cells_[static_cast<std::size_t>(i)] = std::move(layers); }

 private:
  std::vector<std::vector<Layer>> cells_;
  double resolution_ = 0;
};

}  // namespace silofill::continuum::pde
