// Closed-form steady states of one species filling a silo (physics.md §2.1, paper Eq. 1).
// x in (0, L]; never evaluated at x = 0, where theta -> -inf and R -> 0.
#pragma once

namespace silofill::continuum {

// Thin flow with constant velocity v (paper Eq. 1).
double thin_flow_R(double x, double Q, double v, double L);                  // R = Q x/(v L)
double thin_flow_theta(double x, double theta_rep, double v, double gamma);  // theta_rep - v/(gamma x)

// Thin flow with v(theta) = v0 + lambda (theta - theta_rep), conservative advection d(vR)/dx = Q/L.
double conservative_R(double x, double Q, double v0, double L, double lambda, double gamma);
double conservative_velocity(double x, double v0, double lambda, double gamma);  // v0 x/(x + lambda/gamma)
double conservative_theta(double x, double theta_rep, double v0, double lambda, double gamma);

// Thin-flow angle for any steady R(x): the uniform rise Gamma = gamma (theta_rep - theta) R = Q/L gives
// theta = theta_rep - Q/(gamma L R).
double thin_flow_theta_from_R(double R, double theta_rep, double Q, double gamma, double L);

// Thick flow, Gamma = gamma (theta_n - theta): uniform angle theta_n - Q/(gamma L); R as in thin flow.
double thick_flow_theta(double theta_n, double Q, double gamma, double L);

}  // namespace silofill::continuum
