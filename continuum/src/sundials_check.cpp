#include "silofill/continuum/sundials_check.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <kinsol/kinsol.h>

#include <cstdlib>
#include <memory>

namespace silofill::continuum {

void check_cvode(int flag, std::string_view function) {
  if (flag >= 0) return;
  // SUNDIALS 6 returns a malloc'ed name that the caller frees.
  std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag), &std::free);
  throw SundialsError(std::string(function) + " failed: " + (name ? name.get() : "unknown flag") + " (" +
                      std::to_string(flag) + ")");
}

void check_arkode(int flag, std::string_view function) {
  if (flag >= 0) return;
  std::unique_ptr<char, decltype(&std::free)> name(ARKStepGetReturnFlagName(flag), &std::free);
  throw SundialsError(std::string(function) + " failed: " + (name ? name.get() : "unknown flag") + " (" +
                      std::to_string(flag) + ")");
}

std::string kinsol_flag_name(int flag) {
  std::unique_ptr<char, decltype(&std::free)> name(KINGetReturnFlagName(flag), &std::free);
  return (name ? std::string(name.get()) : std::string("unknown flag")) + " (" + std::to_string(flag) + ")";
}

void check_kinsol(int flag, std::string_view function) {
  if (flag >= 0) return;
  throw SundialsError(std::string(function) + " failed: " + kinsol_flag_name(flag));
}

void check_allocation(const void* pointer, std::string_view function) {
  if (pointer == nullptr) throw SundialsError(std::string(function) + " returned null (out of memory?)");
}

SundialsContext::SundialsContext() {
  if (SUNContext_Create(nullptr, &context_) != 0 || context_ == nullptr)
    throw SundialsError("SUNContext_Create failed");
}

SundialsContext::~SundialsContext() { SUNContext_Free(&context_); }

void NVectorDestroy::operator()(N_Vector v) const { N_VDestroy(v); }
void MatrixDestroy::operator()(SUNMatrix m) const { SUNMatDestroy(m); }
void LinearSolverFree::operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }

SolverMemory::SolverMemory(SolverKind kind, void* memory) : kind_(kind), memory_(memory) {
  check_allocation(memory, kind == SolverKind::cvode     ? "CVodeCreate"
                           : kind == SolverKind::arkstep ? "ARKStepCreate"
                           : kind == SolverKind::erkstep ? "ERKStepCreate"
                                                         : "KINCreate");
}

SolverMemory::~SolverMemory() {
  switch (kind_) {
    case SolverKind::cvode:
      CVodeFree(&memory_);
      break;
    case SolverKind::arkstep:
      ARKStepFree(&memory_);
      break;
    case SolverKind::erkstep:
      ERKStepFree(&memory_);
      break;
    case SolverKind::kinsol:
      KINFree(&memory_);
      break;
  }
}

void SolverMemory::check(int flag, std::string_view function) const {
  if (kind_ == SolverKind::cvode)
    check_cvode(flag, function);
  else if (kind_ == SolverKind::kinsol)
    check_kinsol(flag, function);
  else
    check_arkode(flag, function);
}

}  // namespace silofill::continuum
