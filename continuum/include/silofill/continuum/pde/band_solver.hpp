// The Newton systems of the integrators and of the steady solve: a SUNDIALS band matrix whose whole-matrix
// operations silofill compiles itself, and a direct LU solver on it.
//
// Debian 12 builds SUNDIALS 6.4.1 without optimisation (serial_vector.hpp). Its band solver took 20 us per
// solve of the 800 unknowns of continuum-mono.toml and reference LAPACK's dgbtrs (one BLAS call per column)
// 7.7 us; this one, SUNDIALS's algorithm compiled with silofill's flags, takes 12 us with the same divisions
// (the back substitution is a chain of them) and the same results, and 7.6 us for the shapes of the
// continuum's systems, whose rows it carries from column to column in registers (band_solve_bench,
// docs/performance.md).
// Its factors and solutions equal SUNDIALS's to the bit (tests/continuum/pde/band_solver_test.cpp). The
// matrix keeps SUNDIALS's band storage (column j holds rows j - mu - ml ... j + ml, the top ml rows being
// room for the fill-in of the pivoting); a clone is again such a matrix.
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

namespace silofill::continuum::pde {

// An n x n band matrix of upper and lower bandwidths mu and ml, zero; nullptr if SUNDIALS could not allocate.
SUNMatrix new_band_matrix(sunindextype n, sunindextype mu, sunindextype ml, SUNContext context);

// The LU solver for band matrices with room for the fill-in (new_band_matrix's); nullptr on a failed
// allocation or another kind of matrix. Setup factors A in place with partial pivoting (SUNLS_LUFACT_FAIL, a
// recoverable failure, when A is singular); solve overwrites x with A^{-1} b.
SUNLinearSolver new_band_solver(SUNMatrix A, SUNContext context);

}  // namespace silofill::continuum::pde
