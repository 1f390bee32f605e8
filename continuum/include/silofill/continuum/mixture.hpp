// Steady profiles of a binary mixture with constant angles theta_up > theta_dn (paper Eqs. 4-7), the exact
// steady state of closure A with r = gamma psi L/Q (physics.md §2.3). With f = R_up/R:
//
//   f(x) = 1/(1 + (Q_dn/Q_up)(L/x)^r),      x f' = r f (1 - f),   f(L) = Q_up/Q
//   R_up = R f,  R_dn = R (1 - f),  Phi_up = (1 + r (1 - f)) f,  Phi_dn = (1 - r f)(1 - f)
//
// evaluated as logistic functions of a = ln(Q_dn/Q_up) + r ln(L/x), so that neither (L/x)^r at tiny x nor
// large r overflows and R_up ~ x^(1+r) keeps its full relative precision. Phi_dn < 0 where r f > 1: the
// formula then describes erosion of dn grains near the pouring wall (see `erodes_dn`).
#pragma once

namespace silofill::continuum {

struct MixtureFractions {
  double f_up = 0.0;    // R_up / R
  double f_dn = 0.0;    // R_dn / R (= 1 - f_up, computed without cancellation)
  double phi_up = 0.0;  // composition of the deposit
  double phi_dn = 0.0;
  bool erodes_dn = false;  // phi_dn < 0: r f_up > 1
};

MixtureFractions mixture_fractions(double x, double L, double Q_up, double Q_dn, double r);

// r = gamma psi L / Q, closure A.
double closure_a_exponent(double gamma, double psi, double L, double Q);

// Closure A angle for the mixture: sum of Gamma_alpha = Q/L gives theta = theta_dn + psi f_up - Q/(gamma L).
double closure_a_theta(double f_up, double theta_up, double theta_dn, double Q, double gamma, double L);

}  // namespace silofill::continuum
