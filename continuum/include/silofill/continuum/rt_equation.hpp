// The steady rolling-layer profile R(x) of a silo fed with Q at x = L, with the velocity correction
// v(theta) = v0 + lambda (theta - theta_rep) (paper Eq. 3 and docs/conventions.md):
//
//   paper:         R + A ln(R v0/Q) = Q x/(v0 L),   A = lambda Q/(v0 L gamma)
//   minus:         R - A ln(R v0/Q) = Q x/(v0 L)    (non-conservative advection)
//   conservative:  R = Q (x + lambda/gamma)/(v0 L)  (d(vR)/dx = Q/L, zero flux at x = 0)
#pragma once

#include <vector>

#include "silofill/continuum/log_equation.hpp"
#include "silofill/continuum/theory_params.hpp"

namespace silofill::continuum {

struct RtProblem {
  double Q = 0.3;
  double L = 200.0;
  double v0 = 0.9;
  double lambda = 0.0;
  double gamma = 1.0;
  RtForm form = RtForm::paper;

  double kappa() const { return lambda / (L * gamma); }  // kappa = lambda/(L gamma)
  // Signed coefficient c of the reduced equation rho + c ln rho = eta (0 for the conservative form).
  double reduced_coefficient() const;
};

// R at one x in (0, L]; status no_solution below the turning point of a branch with a turning point
// (minus form with lambda > 0, paper form with lambda < 0) and, for the conservative form, where
// x + lambda/gamma <= 0.
Root solve_rt(const RtProblem& problem, double x);

// The x below which there is no solution (0 when every x in (0, L] has one).
double rt_turning_point_x(const RtProblem& problem);

}  // namespace silofill::continuum
