// Wright omega on the real line. Initial approximations by region (series about z = 1, e^z series for
// z << 0, the asymptotic z - ln z + ln z / z for z >> 1) followed by the fourth-order iteration of
// Fritsch, Shafer and Crowley (Comm. ACM 16 (1973) 123), as used by Lawrence, Corless and Jeffrey,
// ACM TOMS 38 (2012) Algorithm 917. The residual r = z - w - ln w is formed directly in terms of z,
// never through e^z.
#include "silofill/continuum/wright_omega.hpp"

#include <cmath>
#include <limits>

namespace silofill::continuum {
namespace {

double initial_guess(double z) {
  if (z < -2.0) {
    const double e = std::exp(z);  // w = e^z (1 - e^z + 3/2 e^{2z} - ...)
    return e * (1.0 - e * (1.0 - 1.5 * e));
  }
  if (z <= 3.0) {
    const double t = z - 1.0;  // Taylor series of omega about z = 1, where omega = 1
    return 1.0 +
           t * (0.5 + t * (1.0 / 16.0 + t * (-1.0 / 192.0 + t * (-1.0 / 3072.0 + t * (13.0 / 61440.0)))));
  }
  const double l = std::log(z);  // asymptotic series for large z
  return z - l + l / z + l * (l - 2.0) / (2.0 * z * z);
}

}  // namespace

double wright_omega(double z) {
  if (std::isnan(z)) return z;
  if (z == std::numeric_limits<double>::infinity()) return z;
  if (z < -745.2) return 0.0;            // e^z is below the smallest subnormal
  if (z > 1e18) return z - std::log(z);  // ln w / w is below half an ulp of w

  double w = initial_guess(z);
  for (int iteration = 0; iteration < 6; ++iteration) {
    const double r = z - w - std::log(w);
    const double wp1 = 1.0 + w;
    const double y = 2.0 * wp1 * (wp1 + 2.0 * r / 3.0);
    const double step = (r / wp1) * (y - r) / (y - 2.0 * r);
    w *= 1.0 + step;
    if (std::abs(step) < 4.0 * std::numeric_limits<double>::epsilon()) break;
  }
  return w;
}

}  // namespace silofill::continuum
