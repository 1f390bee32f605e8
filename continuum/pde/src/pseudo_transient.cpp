#include "silofill/continuum/pde/pseudo_transient.hpp"

#include <sunmatrix/sunmatrix_band.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "silofill/continuum/pde/band_solver.hpp"
#include "silofill/continuum/pde/serial_vector.hpp"
#include "silofill/continuum/sundials_check.hpp"

namespace silofill::continuum::pde {
namespace {

constexpr double kRejectGrowth = 2.0;   // a residual growing more than this is a rejected step
constexpr double kRejectShrink = 0.25;  // dtau after a rejection
constexpr double kMinGrowth = 2.0;      // dtau grows at least this much per step that lowers the residual
constexpr double kMaxGrowth = 10.0;     // and at most this much
constexpr int kMaxRejectsInARow = 20;

// f in units of Q/L. max: the steady criterion's, max(rise, roll residual) (the matrix closure, whose rows
// it would weigh differently, never reaches the Newton solve). rms: weighted by the cell widths, the step
// control's.
struct Residual {
  double max = 0;
  double rms = 0;
};

Residual residual_of(const System& system, const std::vector<double>& y, std::vector<double>& f) {
  const Problem& p = *system.problem;
  evaluate(system, Part::all, 0.0, y.data(), f.data());
  const double rate = p.Q / p.L;
  Residual r;
  double sum = 0;
  for (int i = 0; i < p.N; ++i)
    for (int k = 0; k < p.m; ++k) {
      const double e = std::abs(f[static_cast<std::size_t>(i * p.m + k)]) / rate;
      r.max = std::max(r.max, e);
      sum += e * e * p.dx[static_cast<std::size_t>(i)];
    }
  r.rms = std::sqrt(sum / p.L);
  if (!std::isfinite(r.max) || !std::isfinite(r.rms)) r.max = r.rms = std::numeric_limits<double>::infinity();
  return r;
}

void clip_rolling_layer(const Problem& p, std::vector<double>& y) {
  for (int i = 0; i < p.N; ++i)
    for (int s = 0; s < p.species; ++s) {
      double& R = y[static_cast<std::size_t>(p.R_index(i, s))];
      R = std::max(R, 0.0);
    }
}

// The implicit Euler iterate of y at dtau, y + (I - dtau J)^{-1} dtau f(y), f = f(y) given; false when the
// matrix is singular.
bool euler_step(const System& system, SUNMatrix A, SUNLinearSolver LS, N_Vector b, N_Vector x, double dtau,
                const std::vector<double>& y, const std::vector<double>& f, std::vector<double>& next) {
  const Problem& p = *system.problem;
  double* rhs = N_VGetArrayPointer(b);
  for (std::size_t j = 0; j < f.size(); ++j) rhs[j] = dtau * f[j];
  jacobian(system, Part::all, y.data(), A);
  if (SUNMatScaleAddI(-dtau, A) != SUNMAT_SUCCESS || SUNLinSolSetup(LS, A) != SUNLS_SUCCESS ||
      SUNLinSolSolve(LS, A, x, b, 0.0) != SUNLS_SUCCESS)
    return false;
  const double* d = N_VGetArrayPointer(x);
  for (std::size_t j = 0; j < y.size(); ++j) next[j] = y[j] + d[j];
  clip_rolling_layer(p, next);
  return true;
}

}  // namespace

PseudoTransientOutcome pseudo_transient(const System& system, std::vector<double>& y, double target,
                                        long max_steps) {
  const Problem& p = *system.problem;
  const sunindextype n = p.size();
  SundialsContext ctx;
  NVectorPtr b(new_serial_vector(n, ctx)), x(new_serial_vector(n, ctx));
  check_allocation(b.get(), "new_serial_vector");
  check_allocation(x.get(), "new_serial_vector");
  MatrixPtr A(new_band_matrix(n, p.bandwidth(), p.bandwidth(), ctx));
  check_allocation(A.get(), "new_band_matrix");
  LinearSolverPtr LS(new_band_solver(A.get(), ctx));
  check_allocation(LS.get(), "new_band_solver");
  if (SUNLinSolInitialize(LS.get()) != SUNLS_SUCCESS) throw SundialsError("SUNLinSolInitialize failed");

  std::vector<double> f(y.size()), next(y.size()), f_next(y.size());
  Residual res = residual_of(system, y, f);
  // The transit time of a mean cell at first, and never less unless a step is rejected.
  const double dtau0 = p.L / (p.N * p.v0);
  double dtau = dtau0;
  PseudoTransientOutcome out;
  int rejects_in_a_row = 0;
  while (res.max > target) {
    if (out.steps >= max_steps) {
      out.failure = "no steady state within " + std::to_string(max_steps) + " steps";
      break;
    }
    Residual r;
    r.max = r.rms = std::numeric_limits<double>::infinity();
    if (euler_step(system, A.get(), LS.get(), b.get(), x.get(), dtau, y, f, next))
      r = residual_of(system, next, f_next);
    if (!(r.rms <= kRejectGrowth * res.rms)) {
      ++out.rejected;
      if (++rejects_in_a_row > kMaxRejectsInARow) {
        out.failure = "the residual grew at every step size";
        break;
      }
      dtau *= kRejectShrink;
      continue;
    }
    rejects_in_a_row = 0;
    const double ratio = res.rms / r.rms;
    dtau = std::max(dtau0, dtau * (ratio >= 1 ? std::clamp(ratio, kMinGrowth, kMaxGrowth) : ratio));
    y.swap(next);
    f.swap(f_next);
    res = r;
    ++out.steps;
  }
  out.residual = res.max;
  out.reached = res.max <= target;
  return out;
}

}  // namespace silofill::continuum::pde
