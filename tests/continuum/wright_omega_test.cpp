// Wright omega against Boost's 50-digit Lambert W0(e^z) and against its own defining identity.
#include "silofill/continuum/wright_omega.hpp"

#include <gtest/gtest.h>

#include <boost/math/special_functions/lambert_w.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <limits>

namespace silofill::continuum {
namespace {

using Real = boost::multiprecision::cpp_bin_float_50;

TEST(WrightOmega, MatchesHighPrecisionLambertW) {
  double worst = 0.0;
  for (double z = -708.0; z <= 740.0; z += 0.37) {  // below -708 omega = e^z is subnormal
    const Real reference = boost::math::lambert_w0(exp(Real(z)));
    const double got = wright_omega(z);
    const double err = std::abs(static_cast<double>((Real(got) - reference) / reference));
    worst = std::max(worst, err);
    // relative condition number of omega at z: |z|/(1 + omega)
    const double condition = std::max(1.0, std::abs(z) / (1.0 + got));
    EXPECT_LE(err, 4 * std::numeric_limits<double>::epsilon() * condition) << "z=" << z;
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(WrightOmega, IdentityHoldsFarBeyondExpOverflow) {
  for (double z : {1e3, 1e6, 1e12, 1e17, 1e20, 1e300}) {
    const double w = wright_omega(z);
    ASSERT_TRUE(std::isfinite(w));
    const Real residual = Real(w) + log(Real(w)) - Real(z);
    EXPECT_LE(std::abs(static_cast<double>(residual)), 2 * std::numeric_limits<double>::epsilon() * z) << z;
  }
}

TEST(WrightOmega, SpecialValues) {
  EXPECT_DOUBLE_EQ(wright_omega(1.0), 1.0);
  EXPECT_EQ(wright_omega(-1000.0), 0.0);
  EXPECT_TRUE(std::isnan(wright_omega(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(wright_omega(std::numeric_limits<double>::infinity()), std::numeric_limits<double>::infinity());
  EXPECT_EQ(wright_omega(-std::numeric_limits<double>::infinity()), 0.0);
}

}  // namespace
}  // namespace silofill::continuum
