// The RAII layer's error reporting: every flag becomes an exception naming the call and the flag, also
// the flags that SUNDIALS 6.4's own name functions call "NONE".
#include "silofill/continuum/sundials_check.hpp"

#include <cvode/cvode.h>
#include <gtest/gtest.h>
#include <kinsol/kinsol.h>

#include <string>

namespace silofill::continuum {
namespace {

std::string message_of(void (*check)(int, std::string_view), int flag) {
  try {
    check(flag, "SomeCall");
  } catch (const SundialsError& e) {
    return e.what();
  }
  return "no exception";
}

TEST(SundialsCheck, FlagsBecomeExceptionsNamingCallAndFlag) {
  EXPECT_EQ(message_of(check_cvode, CV_TOO_MUCH_WORK), "SomeCall failed: CV_TOO_MUCH_WORK (-1)");
  EXPECT_EQ(message_of(check_cvode, CV_CONSTR_FAIL), "SomeCall failed: CV_CONSTR_FAIL (-15)");
  EXPECT_EQ(message_of(check_arkode, -19), "SomeCall failed: ARK_CONSTR_FAIL (-19)");
  EXPECT_EQ(message_of(check_kinsol, KIN_LINESEARCH_NONCONV), "SomeCall failed: KIN_LINESEARCH_NONCONV (-5)");
  EXPECT_EQ(message_of(check_kinsol, KIN_SYSFUNC_FAIL), "SomeCall failed: KIN_SYSFUNC_FAIL (-13)");
  EXPECT_EQ(message_of(check_cvode, -99), "SomeCall failed: unknown flag (-99)");
}

TEST(SundialsCheck, SuccessAndWarningsPass) {
  EXPECT_NO_THROW(check_cvode(CV_SUCCESS, "x"));
  EXPECT_NO_THROW(check_cvode(CV_TSTOP_RETURN, "x"));
  EXPECT_NO_THROW(check_kinsol(KIN_STEP_LT_STPTOL, "x"));
}

}  // namespace
}  // namespace silofill::continuum
