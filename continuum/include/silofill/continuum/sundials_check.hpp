// Every SUNDIALS call goes through these: a failing return becomes an exception naming the function
// and the flag, so no solver failure is ever silently ignored.
#pragma once

#include <sundials/sundials_context.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace silofill::continuum {

class SundialsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws SundialsError when flag < 0 (CVODE/ARKODE convention), naming the CVODE flag.
void check_cvode(int flag, std::string_view function);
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

}  // namespace silofill::continuum
