#include "silofill/continuum/pde/rhs.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_band.h>

#include <algorithm>

#include "silofill/continuum/pde/terms.hpp"

namespace silofill::continuum::pde {

void evaluate(const System& system, Part part, double t, const double* y, double* f) {
  const Problem& p = *system.problem;
  std::fill(f, f + p.size(), 0.0);
  if (part != Part::implicit_part) {
    f_advection(p, y, f);
    if (system.source) system.source(t, p, y, f);
  }
  if (part != Part::explicit_part) {
    if (p.matrix)
      f_matrix_exchange(p, y, f);  // spontaneous erosion included (the surface's composition)
    else
      f_exchange(p, y, f);
    if (p.D > 0) f_diffusion(p, y, f);
    if (p.erosion && !p.matrix) f_erosion(p, y, f);
  }
}

void jacobian(const System& system, Part part, const double* y, SUNMatrix J) {
  const Problem& p = *system.problem;
  SUNMatZero(J);
  if (part != Part::implicit_part) J_advection(p, y, J);
  if (part != Part::explicit_part) {
    if (p.matrix)
      J_matrix_exchange(p, y, J);
    else
      J_exchange(p, y, J);
    if (p.D > 0) J_diffusion(p, y, J);
    if (p.erosion && !p.matrix) J_erosion(p, y, J);
  }
}

namespace {

// An exception must not cross the C library; SUNDIALS then stops with a "right-hand side failed" flag.
template <class F>
int guarded(F&& f) {
  try {
    f();
    return 0;
  } catch (...) {
    return -1;
  }
}

int rhs(Part part, double t, N_Vector y, N_Vector f, void* user_data) {
  return guarded([&] {
    evaluate(*static_cast<const System*>(user_data), part, t, N_VGetArrayPointer(y), N_VGetArrayPointer(f));
  });
}

}  // namespace

int rhs_all(double t, N_Vector y, N_Vector f, void* d) { return rhs(Part::all, t, y, f, d); }
int rhs_explicit(double t, N_Vector y, N_Vector f, void* d) { return rhs(Part::explicit_part, t, y, f, d); }
int rhs_implicit(double t, N_Vector y, N_Vector f, void* d) { return rhs(Part::implicit_part, t, y, f, d); }

int jac_all(double, N_Vector y, N_Vector, SUNMatrix J, void* d, N_Vector, N_Vector, N_Vector) {
  return guarded([&] { jacobian(*static_cast<const System*>(d), Part::all, N_VGetArrayPointer(y), J); });
}

int jac_implicit(double, N_Vector y, N_Vector, SUNMatrix J, void* d, N_Vector, N_Vector, N_Vector) {
  return guarded(
      [&] { jacobian(*static_cast<const System*>(d), Part::implicit_part, N_VGetArrayPointer(y), J); });
}

}  // namespace silofill::continuum::pde
