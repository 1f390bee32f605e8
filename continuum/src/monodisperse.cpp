#include "silofill/continuum/monodisperse.hpp"

namespace silofill::continuum {

double thin_flow_R(double x, double Q, double v, double L) { return Q * x / (v * L); }

double thin_flow_theta(double x, double theta_rep, double v, double gamma) {
  return theta_rep - v / (gamma * x);
}

double conservative_R(double x, double Q, double v0, double L, double lambda, double gamma) {
  return Q * (x + lambda / gamma) / (v0 * L);
}

double conservative_velocity(double x, double v0, double lambda, double gamma) {
  return v0 * x / (x + lambda / gamma);
}

double conservative_theta(double x, double theta_rep, double v0, double lambda, double gamma) {
  return theta_rep - v0 / (gamma * x + lambda);
}

double thin_flow_theta_from_R(double R, double theta_rep, double Q, double gamma, double L) {
  return theta_rep - Q / (gamma * L * R);
}

double thick_flow_theta(double theta_n, double Q, double gamma, double L) {
  return theta_n - Q / (gamma * L);
}

}  // namespace silofill::continuum
