#include "silofill/lattice/geometry.hpp"

#include <numbers>

namespace silofill::lattice {

Vec2 unit_vector(Direction d) {
  // exact values rather than cos/sin, so that sums over directions cancel exactly
  constexpr std::array<Vec2, 6> c{{{1.0, 0.0},
                                   {0.5, kRowHeight},
                                   {-0.5, kRowHeight},
                                   {-1.0, 0.0},
                                   {-0.5, -kRowHeight},
                                   {0.5, -kRowHeight}}};
  return c[static_cast<int>(d)];
}

Vec2 node_position(int i, int j) {
  const int parity = ((j % 2) + 2) % 2;
  return {i + 0.5 * parity, j * kRowHeight};
}

double horizontal_velocity(Direction d) { return unit_vector(d).x; }

}  // namespace silofill::lattice
