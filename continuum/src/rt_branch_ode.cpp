#include "silofill/continuum/rt_branch_ode.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <stdexcept>

#include "silofill/continuum/sundials_check.hpp"

namespace silofill::continuum {
namespace {

struct Coefficient {
  double c;
};

// In log variables y = ln rho, tau = ln eta: dy/dtau = eta/(rho + c), smooth down to tiny eta.
int rhs(sunrealtype tau, N_Vector y, N_Vector ydot, void* user_data) {
  const double c = static_cast<Coefficient*>(user_data)->c;
  const double rho = std::exp(NV_Ith_S(y, 0));
  const double denominator = rho + c;
  // Off the branch (rho decreases toward the far wall, so it never exceeds rho(1) = 1): recoverable, CVODE
  // retries with a smaller step and gives up with a flag at a turning point.
  if (!(rho <= 1.0 + 1e-9) || !(denominator > 0.0)) return 1;
  NV_Ith_S(ydot, 0) = std::exp(tau) / denominator;
  return 0;
}

int jacobian(sunrealtype tau, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user_data, N_Vector, N_Vector,
             N_Vector) {
  const double c = static_cast<Coefficient*>(user_data)->c;
  const double rho = std::exp(NV_Ith_S(y, 0));
  const double denominator = rho + c;
  SM_ELEMENT_D(J, 0, 0) = -std::exp(tau) * rho / (denominator * denominator);
  return 0;
}

}  // namespace

std::vector<double> integrate_log_equation_branch(double c, const std::vector<double>& etas,
                                                  const BranchOdeOptions& options) {
  for (double eta : etas)
    if (!(eta > 0.0 && eta <= 1.0))
      throw std::invalid_argument("integrate_log_equation_branch: eta outside (0, 1]");
  if (!(c > -1.0))
    throw std::invalid_argument(
        "integrate_log_equation_branch: for c <= -1, rho(1) = 1 is not on the physical branch");
  if (etas.empty()) return {};

  // Integrate from eta = 1 downward, visiting the requested points in decreasing order.
  std::vector<std::size_t> order(etas.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return etas[a] > etas[b]; });
  const double eta_min = etas[order.back()];

  SundialsContext context;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, decltype(&N_VDestroy)> y(N_VNew_Serial(1, context),
                                                                            &N_VDestroy);
  check_allocation(y.get(), "N_VNew_Serial");
  NV_Ith_S(y.get(), 0) = 0.0;  // ln rho(1) = 0

  void* raw = CVodeCreate(CV_BDF, context);
  check_allocation(raw, "CVodeCreate");
  std::unique_ptr<void*, void (*)(void**)> cvode(new void*(raw), [](void** m) {
    CVodeFree(m);
    delete m;
  });
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, decltype(&SUNMatDestroy)> A(SUNDenseMatrix(1, 1, context),
                                                                                &SUNMatDestroy);
  check_allocation(A.get(), "SUNDenseMatrix");
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, decltype(&SUNLinSolFree)> solver(
      SUNLinSol_Dense(y.get(), A.get(), context), &SUNLinSolFree);
  check_allocation(solver.get(), "SUNLinSol_Dense");

  Coefficient coefficient{c};
  check_cvode(CVodeInit(raw, rhs, 0.0, y.get()), "CVodeInit");
  check_cvode(CVodeSStolerances(raw, options.rtol, options.atol), "CVodeSStolerances");
  check_cvode(CVodeSetUserData(raw, &coefficient), "CVodeSetUserData");
  check_cvode(CVodeSetLinearSolver(raw, solver.get(), A.get()), "CVodeSetLinearSolver");
  check_cvode(CVodeSetJacFn(raw, jacobian), "CVodeSetJacFn");
  check_cvode(CVodeSetMaxNumSteps(raw, 1000000), "CVodeSetMaxNumSteps");
  check_cvode(CVodeSetStopTime(raw, std::log(eta_min)), "CVodeSetStopTime");
  check_cvode(CVodeSetErrFile(raw, nullptr), "CVodeSetErrFile");  // failures are reported by exceptions

  std::vector<double> rho(etas.size());
  for (std::size_t index : order) {
    sunrealtype reached = 0.0;
    if (etas[index] < 1.0)
      check_cvode(CVode(raw, std::log(etas[index]), y.get(), &reached, CV_NORMAL), "CVode");
    rho[index] = std::exp(NV_Ith_S(y.get(), 0));
    if (!std::isfinite(rho[index]) || reached != std::log(etas[index]))
      throw SundialsError("CVode did not reach eta = " + std::to_string(etas[index]) +
                          " on the branch (a turning point in the way?)");
  }
  return rho;
}

}  // namespace silofill::continuum
