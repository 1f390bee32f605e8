#include "silofill/continuum/mixture.hpp"

#include <cmath>

namespace silofill::continuum {

MixtureFractions mixture_fractions(double x, double L, double Q_up, double Q_dn, double r) {
  // f_up = 1/(1 + e^a), f_dn = 1/(1 + e^-a); each evaluated on the side where the exponential is <= 1.
  const double a = std::log(Q_dn / Q_up) + r * std::log(L / x);
  MixtureFractions m;
  if (a > 0.0) {
    const double e = std::exp(-a);
    m.f_up = e / (1.0 + e);
    m.f_dn = 1.0 / (1.0 + e);
  } else {
    const double e = std::exp(a);
    m.f_up = 1.0 / (1.0 + e);
    m.f_dn = e / (1.0 + e);
  }
  m.phi_up = (1.0 + r * m.f_dn) * m.f_up;
  m.phi_dn = (1.0 - r * m.f_up) * m.f_dn;
  m.erodes_dn = m.phi_dn < 0.0;
  return m;
}

double closure_a_exponent(double gamma, double psi, double L, double Q) { return gamma * psi * L / Q; }

double closure_a_theta(double f_up, double theta_up, double theta_dn, double Q, double gamma, double L) {
  return theta_dn + (theta_up - theta_dn) * f_up - Q / (gamma * L);
}

}  // namespace silofill::continuum
