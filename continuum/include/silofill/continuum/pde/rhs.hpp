// The terms combined per scene, and the callbacks SUNDIALS calls. The whole right-hand side is
// advection + exchange, plus diffusion and spontaneous erosion when the scene switches them on (a term
// that is off is not evaluated), plus an optional source (the manufactured-solution test). The IMEX split
// puts advection (and the source) in the explicit part and the stiff rest in the implicit part.
#pragma once

#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include <functional>

#include "silofill/continuum/pde/problem.hpp"

namespace silofill::continuum::pde {

enum class Part { all, explicit_part, implicit_part };

// Adds s(t, x) to f: a manufactured source (tests only).
using Source = std::function<void(double t, const Problem& p, const double* y, double* f)>;

struct System {
  const Problem* problem = nullptr;
  Source source;  // may be empty
};

// f = the chosen part of the right-hand side at (t, y); f is overwritten.
void evaluate(const System& system, Part part, double t, const double* y, double* f);
// J = d(part)/dy, a band matrix of Problem::bandwidth; J is overwritten. The source must not depend on y.
void jacobian(const System& system, Part part, const double* y, SUNMatrix J);

// SUNDIALS callbacks; user_data is a System*. They return 0, or -1 (unrecoverable) on a C++ exception.
int rhs_all(double t, N_Vector y, N_Vector f, void* user_data);
int rhs_explicit(double t, N_Vector y, N_Vector f, void* user_data);
int rhs_implicit(double t, N_Vector y, N_Vector f, void* user_data);
int jac_all(double t, N_Vector y, N_Vector f, SUNMatrix J, void* user_data, N_Vector, N_Vector, N_Vector);
int jac_implicit(double t, N_Vector y, N_Vector f, SUNMatrix J, void* user_data, N_Vector, N_Vector,
                 N_Vector);

}  // namespace silofill::continuum::pde
