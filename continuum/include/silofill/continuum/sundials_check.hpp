// Every SUNDIALS call goes through these: a failing return becomes an exception naming the function
// and the flag, so no solver failure is ever silently ignored.
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace silofill::continuum {

class SundialsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws SundialsError when flag < 0 (CVODE/ARKODE convention), naming the CVODE flag, and with the
// integrator's own text of the failure when record_sundials_message received it.
void check_cvode(int flag, std::string_view function);
// The same for ARKODE's ARKStep and ERKStep (their flags share one name table).
void check_arkode(int flag, std::string_view function);
// The same for KINSOL, and the name of a KINSOL flag (for a failure that is handled, not thrown).
void check_kinsol(int flag, std::string_view function);
std::string kinsol_flag_name(int flag);
// Names of CVODE and ARKODE flags, e.g. "CV_CONSTR_FAIL (-15)" (including those SUNDIALS 6.4 calls NONE).
std::string cvode_flag_name(int flag);
std::string arkode_flag_name(int flag);
// An error handler for CVODE and ARKODE (CVodeSetErrHandlerFn, ARKStepSetErrHandlerFn, ...): instead of
// printing "[CVODE ERROR]" to stderr it keeps the text of the last error (of this thread), which the next
// check_cvode/check_arkode that throws appends to its message. Warnings (error_code > 0) are dropped.
void record_sundials_message(int error_code, const char* module, const char* function, char* msg,
                             void* user_data);
// Throws SundialsError when a constructor returned null.
void check_allocation(const void* pointer, std::string_view function);

// Owns one SUNContext.
class SundialsContext {
 public:
  SundialsContext();
  ~SundialsContext();
  SundialsContext(const SundialsContext&) = delete;
  SundialsContext& operator=(const SundialsContext&) = delete;
  operator SUNContext() const { return context_; }

 private:
  SUNContext context_ = nullptr;
};

// Owners of the SUNDIALS objects the PDE integrators create (each frees with its own destroy call).
struct NVectorDestroy {
  void operator()(N_Vector v) const;
};
struct MatrixDestroy {
  void operator()(SUNMatrix m) const;
};
struct LinearSolverFree {
  void operator()(SUNLinearSolver s) const;
};
using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDestroy>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDestroy>;
using LinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverFree>;

// Owns the memory block of one CVODE, ARKStep or ERKStep integrator or KINSOL solver.
enum class SolverKind { cvode, arkstep, erkstep, kinsol };
class SolverMemory {
 public:
  SolverMemory(SolverKind kind, void* memory);  // throws SundialsError on null
  ~SolverMemory();
  SolverMemory(const SolverMemory&) = delete;
  SolverMemory& operator=(const SolverMemory&) = delete;
  void* get() const { return memory_; }
  // check_cvode, check_arkode or check_kinsol, as the kind requires.
  void check(int flag, std::string_view function) const;

 private:
  SolverKind kind_;
  void* memory_;
};

}  // namespace silofill::continuum
