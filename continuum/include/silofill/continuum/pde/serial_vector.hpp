// The state vector SUNDIALS integrates: a serial N_Vector whose operations silofill compiles itself.
//
// Debian 12's SUNDIALS 6.4.1 (packages 6.4.1+dfsg1-3) is built without optimisation: its serial vector
// operations and its band solver are -O0 code (every loop variable on the stack; `gdb -batch -ex
// 'disassemble N_VWSqrSumLocal_Serial' /usr/lib/x86_64-linux-gnu/libsundials_nvecserial.so`). Its weighted
// RMS norm takes 5.7 us for 800 entries (docs/performance.md), and the integrators spend much of their time
// in such operations. This vector keeps SUNDIALS's serial layout and its memory management (N_VClone,
// N_VDestroy, N_VGetArrayPointer stay SUNDIALS's own, so a clone is again such a vector) and replaces every
// arithmetic operation, norm and fused operation the integrators call by the same arithmetic, in the same
// order, compiled with silofill's flags: every result equals SUNDIALS's to the bit (the fused operations
// equal the fallback SUNDIALS's serial vector takes, as its own are off), so an integration takes the same
// steps as with SUNDIALS's vector (tests/continuum/pde/serial_vector_test.cpp).
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_nvector.h>

namespace silofill::continuum::pde {

// A serial vector of n entries (uninitialised), or nullptr if SUNDIALS could not allocate it.
N_Vector new_serial_vector(sunindextype n, SUNContext context);

}  // namespace silofill::continuum::pde
