#include "silofill/continuum/height_profile.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace silofill::continuum {
namespace {

// GSL's default handler aborts the process; silofill reports every GSL status itself.
void disable_gsl_abort() {
  static const bool once = [] {
    gsl_set_error_handler_off();
    return true;
  }();
  (void)once;
}

struct Integrand {
  const std::function<double(double)>* theta;
  SlopeModel slope;
};

double slope_of(double x, void* data) {
  const auto* integrand = static_cast<const Integrand*>(data);
  const double theta = (*integrand->theta)(x);
  return integrand->slope == SlopeModel::linear ? theta : std::tan(theta);
}

}  // namespace

std::vector<double> height_from_angle(const std::function<double(double)>& theta,
                                      const std::vector<double>& xs, double L, SlopeModel slope,
                                      double x_defined) {
  disable_gsl_abort();
  std::unique_ptr<gsl_integration_cquad_workspace, decltype(&gsl_integration_cquad_workspace_free)> workspace(
      gsl_integration_cquad_workspace_alloc(200), &gsl_integration_cquad_workspace_free);
  if (!workspace) throw GslError("gsl_integration_cquad_workspace_alloc failed");

  Integrand integrand{&theta, slope};
  gsl_function f{&slope_of, &integrand};
  auto integrate = [&](double a, double b) {
    double result = 0.0, abserr = 0.0;
    std::size_t evaluations = 0;
    const int status =
        gsl_integration_cquad(&f, a, b, 0.0, 1e-12, workspace.get(), &result, &abserr, &evaluations);
    if (status != GSL_SUCCESS || !std::isfinite(result))
      throw GslError("gsl_integration_cquad on [" + std::to_string(a) + ", " + std::to_string(b) +
                     "] failed: " + gsl_strerror(status));
    return result;
  };

  std::vector<double> h(xs.size(), std::numeric_limits<double>::quiet_NaN());
  double height = 0.0;  // h at `upper`
  double upper = L;
  for (std::size_t i = xs.size(); i-- > 0;) {
    if (xs[i] < x_defined) break;
    if (xs[i] < upper) height -= integrate(xs[i], upper);
    upper = xs[i];
    h[i] = height;
  }
  return h;
}

double thin_flow_height_linear(double x, double L, double theta_rep, double v, double gamma) {
  return (v / gamma) * std::log(L / x) - theta_rep * (L - x);
}

}  // namespace silofill::continuum
