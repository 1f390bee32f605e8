// What every command of silofill returns: 0 success, 1 a failure while running (solver, output), 2 invalid
// input (scene, options); 130 (interrupted) is lattice_checkpoint.hpp's.
#pragma once

namespace silofill::study {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

}  // namespace silofill::study
