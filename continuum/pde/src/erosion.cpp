// Spontaneous erosion, the BCRE extra term (physics.md §2.1, §3 case 4): where the static slope exceeds
// theta_max, static grains start to roll whether or not grains roll over them,
//
//   dh/dt -= e S(theta_i - theta_max),   dR/dt += e S(theta_i - theta_max),
//
// with theta_i the exchange's cell angle (upwinded toward the far wall) and S the positive part rounded
// over kink_width (smooth_ramp), so that below theta_max nothing at all happens. The wall cell, which only
// receives and deposits, does not erode. One species only: a mixture would need the composition of the
// eroded surface (make_problem refuses it).
#include <array>

#include "silofill/continuum/pde/cell_angle.hpp"
#include "silofill/continuum/pde/stencil.hpp"
#include "silofill/continuum/pde/terms.hpp"

namespace silofill::continuum::pde {
namespace {

template <class Sink>
void erosion_term(const Problem& p, Sink& sink) {
  for (int i = 1; i < p.N; ++i) {
    auto rate = [&](const auto& h) {
      return p.erosion_rate * smooth_ramp(cell_angle(p, i, h.data()) - p.theta_max, p.kink_width);
    };
    sink.emit(cell_angle_stencil(p, i), rate, {{p.h_index(i), -1.0}, {p.R_index(i, 0), 1.0}});
  }
}

}  // namespace

void f_erosion(const Problem& p, const double* y, double* f) {
  RhsSink sink{y, f};
  erosion_term(p, sink);
}

void J_erosion(const Problem& p, const double* y, SUNMatrix J) {
  JacobianSink sink{y, J};
  erosion_term(p, sink);
}

}  // namespace silofill::continuum::pde
