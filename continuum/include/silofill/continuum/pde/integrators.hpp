// The three time integrators of the method of lines, behind one interface, every SUNDIALS call checked
// (sundials_check.hpp): CVODE BDF with Newton on the banded analytic Jacobian (default); ARKODE ARK IMEX
// with advection explicit and the stiff exchange implicit (banded Jacobian of the exchange only); ARKODE
// explicit Runge-Kutta (the default adaptive order-4 pair; SUNDIALS 6.4 ships no SSP table). The fluxes and
// the exchange read R as max(R, 0); with continuum.positivity = "constraint" (the default) R >= 0 is also a
// SUNDIALS inequality constraint. That constraint keeps R within round-off of 0 on stiff grids, but
// SUNDIALS's handling of it breaks the mass balance at loose absolute tolerances (2e-10 at atol 1e-10) and
// stopped the lambda = 2 transient with CV_CONSTR_FAIL; "fluxes" conserves mass to round-off at every
// tolerance (docs/continuum.md, "Positivity").
#pragma once

#include <sundials/sundials_context.h>

#include <memory>
#include <string>
#include <vector>

#include "silofill/continuum/pde/pde_params.hpp"
#include "silofill/continuum/pde/rhs.hpp"

namespace silofill::continuum::pde {

struct SolverStats {
  std::string method;  // e.g. "CVODE BDF, banded Newton"
  long steps = 0;
  long rhs_evals = 0;           // evaluations of the (explicit part of the) right-hand side
  long rhs_evals_implicit = 0;  // ARKODE IMEX: of the implicit part
  long jacobian_evals = 0;
  long linear_setups = 0;
  long error_test_fails = 0;
  long nonlinear_iters = 0;
  long nonlinear_conv_fails = 0;
};

// total += s, count by count (the method name is left alone).
void accumulate(SolverStats& total, const SolverStats& s);

class TimeIntegrator {
 public:
  virtual ~TimeIntegrator() = default;
  // Integrates to t_out (interpolating; internal steps may pass it); throws SundialsError on failure.
  virtual void advance(double t_out) = 0;
  // One internal step, never past t_stop (for updates between steps: the stratigraphy).
  virtual void step(double t_stop) = 0;
  virtual SolverStats stats() const = 0;
  double t() const { return t_; }
  const std::vector<double>& y() const { return y_; }

 protected:
  double t_ = 0;
  std::vector<double> y_;
};

// system must outlive the integrator. rtol as given; the absolute tolerance is atol Q/v0 for R and atol L
// for h (PdeParams::atol is relative to those scales).
std::unique_ptr<TimeIntegrator> make_integrator(const System& system, const PdeParams& params,
                                                const std::vector<double>& y0, double t0, SUNContext context);

}  // namespace silofill::continuum::pde
