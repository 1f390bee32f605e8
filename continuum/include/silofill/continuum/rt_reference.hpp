// A slow, independent high-precision reference for rho + c ln rho = eta: bracketed TOMS 748 root finding
// on ln rho in 50-digit arithmetic (Boost.Multiprecision), with the branch fixed by the bracket
// (ln rho >= ln k for c = -k < 0). Used by the tests and the benchmark to measure solve_log_equation.
#pragma once

#include "silofill/continuum/log_equation.hpp"

namespace silofill::continuum {

// The root rounded to double. Same status convention as solve_log_equation; the existence decision is
// made in 50 digits.
Root solve_log_equation_reference(double c, double eta);

}  // namespace silofill::continuum
