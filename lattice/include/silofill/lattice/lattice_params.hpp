// Parameters of the granular-media lattice gas (GMLG) that the paper fixes. The engine itself and its
// [CHOICE] parameters arrive with the lattice engine (issue 3); until then these are validated and recorded.
#pragma once

namespace silofill::lattice {

struct LatticeParams {
  double epsilon = 0.25;  // restitution: probability that a collision conserves energy
  double mu = 0.25;       // friction: probability that a mover arriving at a bulk node stops
};

}  // namespace silofill::lattice
