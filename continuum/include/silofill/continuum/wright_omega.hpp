// The Wright omega function on the real line: the unique real w > 0 with w + ln w = z.
// Computed without forming e^z, so it neither overflows for large z nor loses accuracy for negative z.
#pragma once

namespace silofill::continuum {

// Relative error below 4 ulp times the condition number max(1, |z|/(1 + omega)) for z >= -708 (below, omega ~
// e^z is subnormal and has fewer digits); +inf for z = +inf, 0 for z = -inf (and below about -745, where w =
// e^z underflows). NaN in, NaN out.
double wright_omega(double z);

}  // namespace silofill::continuum
