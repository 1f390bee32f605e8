#include "silofill/continuum/sundials_check.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>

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
                                                         : "ERKStepCreate");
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
  }
}

void SolverMemory::check(int flag, std::string_view function) const {
  if (kind_ == SolverKind::cvode)
    check_cvode(flag, function);
  else
    check_arkode(flag, function);
}

}  // namespace silofill::continuum
