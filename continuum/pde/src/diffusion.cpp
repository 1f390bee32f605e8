// Diffusion of the rolling layer, the BCRE extra term D d2R/dx2 (physics.md §2.1), in flux form so that
// it conserves mass exactly: the face flux D (R_i - R_{i-1}) / (x_i - x_{i-1}) between every two cells and
// none through the walls (the inflow at x = L is advective). Only evaluated when D > 0 (rhs.cpp): a scene
// without diffusion pays nothing for it.
#include <array>

#include "silofill/continuum/pde/stencil.hpp"
#include "silofill/continuum/pde/terms.hpp"

namespace silofill::continuum::pde {
namespace {

template <class Sink>
void diffusion_term(const Problem& p, Sink& sink) {
  for (int s = 0; s < p.species; ++s)
    for (int i = 1; i < p.N; ++i) {
      const std::array<int, 2> cols{p.R_index(i - 1, s), p.R_index(i, s)};
      const double k = p.D / (p.xc[static_cast<std::size_t>(i)] - p.xc[static_cast<std::size_t>(i) - 1]);
      auto flux = [&](const auto& a) { return k * (a[1] - a[0]); };  // toward +x when R rises with x
      sink.emit(cols, flux,
                {{p.R_index(i - 1, s), 1.0 / p.dx[static_cast<std::size_t>(i) - 1]},
                 {p.R_index(i, s), -1.0 / p.dx[static_cast<std::size_t>(i)]}});
    }
}

}  // namespace

void f_diffusion(const Problem& p, const double* y, double* f) {
  RhsSink sink{y, f};
  diffusion_term(p, sink);
}

void J_diffusion(const Problem& p, const double* y, SUNMatrix J) {
  JacobianSink sink{y, J};
  diffusion_term(p, sink);
}

}  // namespace silofill::continuum::pde
