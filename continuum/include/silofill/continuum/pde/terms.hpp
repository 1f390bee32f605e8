// The terms of the surface-flow equations, each one right-hand-side function and one Jacobian (the
// SUNDIALS examples' f_/J_ pairs). f_* add their contribution to f; J_* add theirs to a band matrix
// (Problem::bandwidth below and above the diagonal). The caller zeroes f and J and combines the terms.
//
//   advection  (advection.cpp): dR_s/dt += d(v R_s)/dx   or   v(theta) dR_s/dx   (Problem::advection)
//   exchange   (exchange.cpp):  dR_s/dt -= Gamma_s,  dh/dt += sum_s Gamma_s - Q/L  (co-moving frame)
//   diffusion  (diffusion.cpp): dR_s/dt += D d2R_s/dx2                      (BCRE; only when D > 0)
//   erosion    (erosion.cpp):   dR/dt += e S(theta - theta_max), dh/dt -= the same (spontaneous; when on)
#pragma once

#include <sundials/sundials_matrix.h>

#include "silofill/continuum/pde/problem.hpp"

namespace silofill::continuum::pde {

void f_advection(const Problem& p, const double* y, double* f);
void J_advection(const Problem& p, const double* y, SUNMatrix J);

void f_exchange(const Problem& p, const double* y, double* f);
void J_exchange(const Problem& p, const double* y, SUNMatrix J);

// closure = matrix (matrix_exchange.cpp): replaces f_exchange; also the active layer's phi and S rows.
void f_matrix_exchange(const Problem& p, const double* y, double* f);
void J_matrix_exchange(const Problem& p, const double* y, SUNMatrix J);
void matrix_exchange_rates(const Problem& p, const double* y, double* gamma_out);

void f_diffusion(const Problem& p, const double* y, double* f);
void J_diffusion(const Problem& p, const double* y, SUNMatrix J);

void f_erosion(const Problem& p, const double* y, double* f);
void J_erosion(const Problem& p, const double* y, SUNMatrix J);

// Exchange rate Gamma_s of every cell (for the deposit composition Phi_s = Gamma_s / sum Gamma), N x species.
void exchange_rates(const Problem& p, const double* y, double* gamma_out);

}  // namespace silofill::continuum::pde
