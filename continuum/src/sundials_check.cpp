#include "silofill/continuum/sundials_check.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <kinsol/kinsol.h>

#include <cstdlib>
#include <memory>

namespace silofill::continuum {
namespace {

// SUNDIALS 6.4's name functions answer "NONE" for a few flags of their own headers; these fill the gaps.
struct FlagName {
  int flag;
  const char* name;
};
constexpr FlagName kCvodeGaps[] = {{-15, "CV_CONSTR_FAIL"}, {-28, "CV_VECTOROP_ERR"}};
constexpr FlagName kArkodeGaps[] = {{-19, "ARK_CONSTR_FAIL"}};
constexpr FlagName kKinsolGaps[] = {{-13, "KIN_SYSFUNC_FAIL"},
                                    {-14, "KIN_FIRST_SYSFUNC_ERR"},
                                    {-15, "KIN_REPTD_SYSFUNC_ERR"},
                                    {-16, "KIN_VECTOROP_ERR"},
                                    {-17, "KIN_CONTEXT_ERR"}};

template <std::size_t n>
std::string flag_name(char* from_library, int flag, const FlagName (&gaps)[n]) {
  std::unique_ptr<char, decltype(&std::free)> owned(from_library, &std::free);  // SUNDIALS mallocs it
  std::string name = owned ? owned.get() : "";
  if (name.empty() || name == "NONE") {
    name = "unknown flag";
    for (const FlagName& g : gaps)
      if (g.flag == flag) name = g.name;
  }
  return name + " (" + std::to_string(flag) + ")";
}

thread_local std::string last_message;

// The text record_sundials_message kept, as " (...)", consumed.
std::string take_message() {
  if (last_message.empty()) return "";
  std::string m = " (" + last_message + ")";
  last_message.clear();
  return m;
}

}  // namespace

void record_sundials_message(int error_code, const char* module, const char* function, char* msg, void*) {
  if (error_code > 0) return;
  last_message =
      std::string(module ? module : "") + "::" + (function ? function : "") + ": " + (msg ? msg : "");
}

std::string cvode_flag_name(int flag) { return flag_name(CVodeGetReturnFlagName(flag), flag, kCvodeGaps); }
std::string arkode_flag_name(int flag) {
  return flag_name(ARKStepGetReturnFlagName(flag), flag, kArkodeGaps);
}
std::string kinsol_flag_name(int flag) { return flag_name(KINGetReturnFlagName(flag), flag, kKinsolGaps); }

void check_cvode(int flag, std::string_view function) {
  if (flag >= 0) return;
  throw SundialsError(std::string(function) + " failed: " + cvode_flag_name(flag) + take_message());
}

void check_arkode(int flag, std::string_view function) {
  if (flag >= 0) return;
  throw SundialsError(std::string(function) + " failed: " + arkode_flag_name(flag) + take_message());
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
