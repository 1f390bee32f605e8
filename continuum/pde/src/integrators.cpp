#include "silofill/continuum/pde/integrators.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_band.h>

#include <algorithm>

#include "silofill/continuum/pde/band_solver.hpp"
#include "silofill/continuum/pde/serial_vector.hpp"
#include "silofill/continuum/sundials_check.hpp"

namespace silofill::continuum::pde {
namespace {

constexpr long kMaxSteps = 50'000'000;  // per advance(); the run's t_max and max_steps are the real limits

// Steps one advance() may take: a run's step budget (PdeParams::max_steps) bounds every advance too.
long steps_per_advance(const PdeParams& d) {
  return d.max_steps > 0 ? std::min(d.max_steps, kMaxSteps) : kMaxSteps;
}

// The state, tolerance and constraint vectors and, for the implicit methods, the band matrix and solver.
struct Vectors {
  NVectorPtr y, atol, constraints;
  MatrixPtr A;
  LinearSolverPtr LS;

  Vectors(const System& s, const PdeParams& d, const std::vector<double>& y0, SUNContext ctx, bool implicit) {
    const Problem& p = *s.problem;
    const sunindextype n = p.size();
    y.reset(new_serial_vector(n, ctx));
    atol.reset(new_serial_vector(n, ctx));
    constraints.reset(new_serial_vector(n, ctx));
    check_allocation(y.get(), "new_serial_vector");
    check_allocation(atol.get(), "new_serial_vector");
    check_allocation(constraints.get(), "new_serial_vector");
    std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(y.get()));
    double* a = N_VGetArrayPointer(atol.get());
    double* c = N_VGetArrayPointer(constraints.get());
    for (int i = 0; i < p.N; ++i) {
      a[p.h_index(i)] = d.atol * p.L;
      c[p.h_index(i)] = 0.0;
      for (int k = 0; k < p.species; ++k) {
        a[p.R_index(i, k)] = d.atol * p.Q / p.v0;
        c[p.R_index(i, k)] = 1.0;  // R >= 0
      }
      if (p.matrix) {  // the active layer's up fraction and the up grains below it
        a[p.phi_index(i)] = d.atol;
        c[p.phi_index(i)] = 0.0;
        a[p.S_index(i)] = d.atol * p.L;
        c[p.S_index(i)] = 0.0;
      }
    }
    if (implicit) {
      A.reset(new_band_matrix(n, p.bandwidth(), p.bandwidth(), ctx));
      check_allocation(A.get(), "new_band_matrix");
      LS.reset(new_band_solver(A.get(), ctx));
      check_allocation(LS.get(), "new_band_solver");
    }
  }
};

class Cvode final : public TimeIntegrator {
 public:
  Cvode(const System& s, const PdeParams& d, const std::vector<double>& y0, double t0, SUNContext ctx)
      : v_(s, d, y0, ctx, true), mem_(SolverKind::cvode, CVodeCreate(CV_BDF, ctx)) {
    t_ = t0;
    y_ = y0;
    void* m = mem_.get();
    check_cvode(CVodeInit(m, rhs_all, t0, v_.y.get()), "CVodeInit");
    check_cvode(CVodeSVtolerances(m, d.rtol, v_.atol.get()), "CVodeSVtolerances");
    check_cvode(CVodeSetUserData(m, const_cast<System*>(&s)), "CVodeSetUserData");
    check_cvode(CVodeSetLinearSolver(m, v_.LS.get(), v_.A.get()), "CVodeSetLinearSolver");
    check_cvode(CVodeSetJacFn(m, jac_all), "CVodeSetJacFn");
    check_cvode(CVodeSetMaxNumSteps(m, steps_per_advance(d)), "CVodeSetMaxNumSteps");
    check_cvode(CVodeSetErrHandlerFn(m, record_sundials_message, nullptr), "CVodeSetErrHandlerFn");
    if (d.positivity == Positivity::constraint)
      check_cvode(CVodeSetConstraints(m, v_.constraints.get()), "CVodeSetConstraints");
  }
  void advance(double t_out) override {
    check_cvode(CVode(mem_.get(), t_out, v_.y.get(), &t_, CV_NORMAL), "CVode");
    const double* a = N_VGetArrayPointer(v_.y.get());
    std::copy(a, a + y_.size(), y_.begin());
  }
  void step(double t_stop) override {
    check_cvode(CVodeSetStopTime(mem_.get(), t_stop), "CVodeSetStopTime");
    check_cvode(CVode(mem_.get(), t_stop, v_.y.get(), &t_, CV_ONE_STEP), "CVode");
    const double* a = N_VGetArrayPointer(v_.y.get());
    std::copy(a, a + y_.size(), y_.begin());
  }
  SolverStats stats() const override {
    SolverStats s;
    s.method = "CVODE BDF, Newton with banded analytic Jacobian";
    void* m = mem_.get();
    check_cvode(CVodeGetNumSteps(m, &s.steps), "CVodeGetNumSteps");
    check_cvode(CVodeGetNumRhsEvals(m, &s.rhs_evals), "CVodeGetNumRhsEvals");
    check_cvode(CVodeGetNumJacEvals(m, &s.jacobian_evals), "CVodeGetNumJacEvals");
    check_cvode(CVodeGetNumLinSolvSetups(m, &s.linear_setups), "CVodeGetNumLinSolvSetups");
    check_cvode(CVodeGetNumErrTestFails(m, &s.error_test_fails), "CVodeGetNumErrTestFails");
    check_cvode(CVodeGetNumNonlinSolvIters(m, &s.nonlinear_iters), "CVodeGetNumNonlinSolvIters");
    check_cvode(CVodeGetNumNonlinSolvConvFails(m, &s.nonlinear_conv_fails), "CVodeGetNumNonlinSolvConvFails");
    return s;
  }

 private:
  Vectors v_;
  SolverMemory mem_;
};

class ArkImex final : public TimeIntegrator {
 public:
  ArkImex(const System& s, const PdeParams& d, const std::vector<double>& y0, double t0, SUNContext ctx)
      : v_(s, d, y0, ctx, true),
        mem_(SolverKind::arkstep, ARKStepCreate(rhs_explicit, rhs_implicit, t0, v_.y.get(), ctx)) {
    t_ = t0;
    y_ = y0;
    void* m = mem_.get();
    check_arkode(ARKStepSVtolerances(m, d.rtol, v_.atol.get()), "ARKStepSVtolerances");
    check_arkode(ARKStepSetUserData(m, const_cast<System*>(&s)), "ARKStepSetUserData");
    check_arkode(ARKStepSetLinearSolver(m, v_.LS.get(), v_.A.get()), "ARKStepSetLinearSolver");
    check_arkode(ARKStepSetJacFn(m, jac_implicit), "ARKStepSetJacFn");
    check_arkode(ARKStepSetMaxNumSteps(m, steps_per_advance(d)), "ARKStepSetMaxNumSteps");
    check_arkode(ARKStepSetErrHandlerFn(m, record_sundials_message, nullptr), "ARKStepSetErrHandlerFn");
    if (d.positivity == Positivity::constraint)
      check_arkode(ARKStepSetConstraints(m, v_.constraints.get()), "ARKStepSetConstraints");
  }
  void advance(double t_out) override {
    check_arkode(ARKStepEvolve(mem_.get(), t_out, v_.y.get(), &t_, ARK_NORMAL), "ARKStepEvolve");
    const double* a = N_VGetArrayPointer(v_.y.get());
    std::copy(a, a + y_.size(), y_.begin());
  }
  void step(double t_stop) override {
    check_arkode(ARKStepSetStopTime(mem_.get(), t_stop), "ARKStepSetStopTime");
    check_arkode(ARKStepEvolve(mem_.get(), t_stop, v_.y.get(), &t_, ARK_ONE_STEP), "ARKStepEvolve");
    const double* a = N_VGetArrayPointer(v_.y.get());
    std::copy(a, a + y_.size(), y_.begin());
  }
  SolverStats stats() const override {
    SolverStats s;
    s.method = "ARKODE ARK IMEX (order 4): advection explicit, exchange implicit with banded Jacobian";
    void* m = mem_.get();
    check_arkode(ARKStepGetNumSteps(m, &s.steps), "ARKStepGetNumSteps");
    check_arkode(ARKStepGetNumRhsEvals(m, &s.rhs_evals, &s.rhs_evals_implicit), "ARKStepGetNumRhsEvals");
    check_arkode(ARKStepGetNumJacEvals(m, &s.jacobian_evals), "ARKStepGetNumJacEvals");
    check_arkode(ARKStepGetNumLinSolvSetups(m, &s.linear_setups), "ARKStepGetNumLinSolvSetups");
    check_arkode(ARKStepGetNumErrTestFails(m, &s.error_test_fails), "ARKStepGetNumErrTestFails");
    check_arkode(ARKStepGetNumNonlinSolvIters(m, &s.nonlinear_iters), "ARKStepGetNumNonlinSolvIters");
    check_arkode(ARKStepGetNumNonlinSolvConvFails(m, &s.nonlinear_conv_fails),
                 "ARKStepGetNumNonlinSolvConvFails");
    return s;
  }

 private:
  Vectors v_;
  SolverMemory mem_;
};

class Erk final : public TimeIntegrator {
 public:
  Erk(const System& s, const PdeParams& d, const std::vector<double>& y0, double t0, SUNContext ctx)
      : v_(s, d, y0, ctx, false), mem_(SolverKind::erkstep, ERKStepCreate(rhs_all, t0, v_.y.get(), ctx)) {
    t_ = t0;
    y_ = y0;
    void* m = mem_.get();
    check_arkode(ERKStepSVtolerances(m, d.rtol, v_.atol.get()), "ERKStepSVtolerances");
    check_arkode(ERKStepSetUserData(m, const_cast<System*>(&s)), "ERKStepSetUserData");
    check_arkode(ERKStepSetMaxNumSteps(m, steps_per_advance(d)), "ERKStepSetMaxNumSteps");
    check_arkode(ERKStepSetErrHandlerFn(m, record_sundials_message, nullptr), "ERKStepSetErrHandlerFn");
    if (d.positivity == Positivity::constraint)
      check_arkode(ERKStepSetConstraints(m, v_.constraints.get()), "ERKStepSetConstraints");
  }
  void advance(double t_out) override {
    check_arkode(ERKStepEvolve(mem_.get(), t_out, v_.y.get(), &t_, ARK_NORMAL), "ERKStepEvolve");
    const double* a = N_VGetArrayPointer(v_.y.get());
    std::copy(a, a + y_.size(), y_.begin());
  }
  void step(double t_stop) override {
    check_arkode(ERKStepSetStopTime(mem_.get(), t_stop), "ERKStepSetStopTime");
    check_arkode(ERKStepEvolve(mem_.get(), t_stop, v_.y.get(), &t_, ARK_ONE_STEP), "ERKStepEvolve");
    const double* a = N_VGetArrayPointer(v_.y.get());
    std::copy(a, a + y_.size(), y_.begin());
  }
  SolverStats stats() const override {
    SolverStats s;
    s.method = "ARKODE ERK, adaptive order 4";
    void* m = mem_.get();
    check_arkode(ERKStepGetNumSteps(m, &s.steps), "ERKStepGetNumSteps");
    check_arkode(ERKStepGetNumRhsEvals(m, &s.rhs_evals), "ERKStepGetNumRhsEvals");
    check_arkode(ERKStepGetNumErrTestFails(m, &s.error_test_fails), "ERKStepGetNumErrTestFails");
    return s;
  }

 private:
  Vectors v_;
  SolverMemory mem_;
};

}  // namespace

void accumulate(SolverStats& total, const SolverStats& s) {
  total.steps += s.steps;
  total.rhs_evals += s.rhs_evals;
  total.rhs_evals_implicit += s.rhs_evals_implicit;
  total.jacobian_evals += s.jacobian_evals;
  total.linear_setups += s.linear_setups;
  total.error_test_fails += s.error_test_fails;
  total.nonlinear_iters += s.nonlinear_iters;
  total.nonlinear_conv_fails += s.nonlinear_conv_fails;
}

std::unique_ptr<TimeIntegrator> make_integrator(const System& system, const PdeParams& params,
                                                const std::vector<double>& y0, double t0,
                                                SUNContext context) {
  switch (params.integrator) {
    case Integrator::cvode_bdf:
      return std::make_unique<Cvode>(system, params, y0, t0, context);
    case Integrator::arkode_imex:
      return std::make_unique<ArkImex>(system, params, y0, t0, context);
    case Integrator::arkode_erk:
      return std::make_unique<Erk>(system, params, y0, t0, context);
  }
  throw std::invalid_argument("unknown integrator");
}

}  // namespace silofill::continuum::pde
