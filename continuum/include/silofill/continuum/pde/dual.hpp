// A forward-mode dual number with K partial derivatives. Every PDE term is written once, as a template on
// its scalar type: evaluated on doubles it is the right-hand side, on Dual<K> seeded with the stencil's
// unknowns it gives the exact (analytic, not finite-difference) row of the term's Jacobian. The RHS and
// its Jacobian therefore cannot disagree. Branches (minmod, max) follow the value, as in the RHS.
#pragma once

#include <array>
#include <cmath>

namespace silofill::continuum::pde {

template <int K>
struct Dual {
  double v = 0.0;
  std::array<double, K> d{};

  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: constants convert implicitly, as for double
  static Dual seed(double value, int k) {
    Dual x(value);
    x.d[static_cast<std::size_t>(k)] = 1.0;
    return x;
  }
};

inline double value(double x) { return x; }
template <int K>
double value(const Dual<K>& x) {
  return x.v;
}

template <int K>
Dual<K> operator-(Dual<K> a) {
  a.v = -a.v;
  for (double& x : a.d) x = -x;
  return a;
}
template <int K>
Dual<K> operator+(Dual<K> a, const Dual<K>& b) {
  a.v += b.v;
  for (int k = 0; k < K; ++k) a.d[k] += b.d[k];
  return a;
}
template <int K>
Dual<K> operator-(Dual<K> a, const Dual<K>& b) {
  a.v -= b.v;
  for (int k = 0; k < K; ++k) a.d[k] -= b.d[k];
  return a;
}
template <int K>
Dual<K> operator*(const Dual<K>& a, const Dual<K>& b) {
  Dual<K> c(a.v * b.v);
  for (int k = 0; k < K; ++k) c.d[k] = a.d[k] * b.v + a.v * b.d[k];
  return c;
}
template <int K>
Dual<K> operator/(const Dual<K>& a, const Dual<K>& b) {
  Dual<K> c(a.v / b.v);
  for (int k = 0; k < K; ++k) c.d[k] = (a.d[k] - c.v * b.d[k]) / b.v;
  return c;
}
template <int K>
Dual<K> operator+(Dual<K> a, double b) {
  a.v += b;
  return a;
}
template <int K>
Dual<K> operator+(double b, Dual<K> a) {
  a.v += b;
  return a;
}
template <int K>
Dual<K> operator-(Dual<K> a, double b) {
  a.v -= b;
  return a;
}
template <int K>
Dual<K> operator-(double b, const Dual<K>& a) {
  return -a + b;
}
template <int K>
Dual<K> operator*(Dual<K> a, double b) {
  a.v *= b;
  for (double& x : a.d) x *= b;
  return a;
}
template <int K>
Dual<K> operator*(double b, Dual<K> a) {
  return a * b;
}
template <int K>
Dual<K> operator/(Dual<K> a, double b) {
  return a * (1.0 / b);
}
template <int K>
Dual<K> operator/(double a, const Dual<K>& b) {
  return Dual<K>(a) / b;
}

template <int K>
Dual<K> atan(const Dual<K>& a) {
  Dual<K> c(std::atan(a.v));
  const double s = 1.0 / (1.0 + a.v * a.v);
  for (int k = 0; k < K; ++k) c.d[k] = s * a.d[k];
  return c;
}
using std::atan;

// max(x, 0): R >= 0 is kept by evaluating every flux on the non-negative part of R.
template <class T>
T positive_part(const T& x) {
  return value(x) > 0.0 ? x : T(0.0);
}

template <class T>
T max_of(const T& a, double b) {
  return value(a) > b ? a : T(b);
}

// The positive part with its kink rounded off over a width w > 0 (physics.md §3 case 12: Newton chatters
// at a kink): 0 for x <= 0, x^2/(2w) for 0 < x < w, x - w/2 beyond. Continuously differentiable, and exactly
// zero below 0, so an effect below its threshold does nothing at all.
template <class T>
T smooth_ramp(const T& x, double w) {
  const double a = value(x);
  if (a <= 0.0) return T(0.0);
  if (a < w) return x * x / (2.0 * w);
  return x - 0.5 * w;
}

// minmod(a, b): the smaller in magnitude when both have the same sign, else 0.
template <class T>
T minmod(const T& a, const T& b) {
  if (value(a) * value(b) <= 0.0) return T(0.0);
  return std::abs(value(a)) <= std::abs(value(b)) ? a : b;
}

}  // namespace silofill::continuum::pde
