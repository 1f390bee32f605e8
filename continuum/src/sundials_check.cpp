#include "silofill/continuum/sundials_check.hpp"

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

void check_allocation(const void* pointer, std::string_view function) {
  if (pointer == nullptr) throw SundialsError(std::string(function) + " returned null (out of memory?)");
}

SundialsContext::SundialsContext() {
  if (SUNContext_Create(nullptr, &context_) != 0 || context_ == nullptr)
    throw SundialsError("SUNContext_Create failed");
}

SundialsContext::~SundialsContext() { SUNContext_Free(&context_); }

}  // namespace silofill::continuum
