// The triangular lattice of the GMLG (physics.md §1.2): horizontal rows, row j at height j sqrt(3)/2, odd
// rows shifted right by one half ("odd-r" storage: node (i, j) sits at x = i + (j mod 2)/2).
// Directions k = 0..5 are E, NE, NW, W, SW, SE with unit vectors c_k = (cos k pi/3, sin k pi/3).
#pragma once

#include <array>
#include <cstdint>

namespace silofill::lattice {

enum class Direction : std::uint8_t { E = 0, NE = 1, NW = 2, W = 3, SW = 4, SE = 5 };
inline constexpr int kDirections = 6;

struct Offset {
  int di, dj;
};

struct Vec2 {
  double x, y;
};

// Height of one row in lattice constants: the only place sqrt(3)/2 is written down.
inline constexpr double kRowHeight = 0.86602540378443864676;

constexpr Direction opposite(Direction d) { return static_cast<Direction>((static_cast<int>(d) + 3) % 6); }

// Offset (di, dj) to the neighbour in direction d of a node in row j.
constexpr Offset neighbour_offset(Direction d, int j) {
  constexpr std::array<Offset, 6> even{{{+1, 0}, {0, +1}, {-1, +1}, {-1, 0}, {-1, -1}, {0, -1}}};
  constexpr std::array<Offset, 6> odd{{{+1, 0}, {+1, +1}, {0, +1}, {-1, 0}, {0, -1}, {+1, -1}}};
  return ((j % 2) + 2) % 2 == 0 ? even[static_cast<int>(d)] : odd[static_cast<int>(d)];
}

// Unit vector c_d.
Vec2 unit_vector(Direction d);

// Physical position of node (i, j).
Vec2 node_position(int i, int j);

// Horizontal velocity component of a mover in direction d: E/W = +-1, diagonals +-1/2.
double horizontal_velocity(Direction d);

}  // namespace silofill::lattice
