#include "silofill/compare/rt_transform_fit.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "silofill/compare/linear_fit.hpp"
#include "silofill/continuum/rt_equation.hpp"

namespace silofill::compare {

namespace {

using continuum::RtForm;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double form_sign(RtForm form) { return form == RtForm::paper ? 1.0 : form == RtForm::minus ? -1.0 : 0.0; }

continuum::RtProblem problem_of(RtForm form, double Q, double L, double v0, double ell) {
  // R depends on lambda and gamma only through ell = lambda/gamma: gamma = 1, lambda = ell.
  continuum::RtProblem p;
  p.Q = Q;
  p.L = L;
  p.v0 = v0;
  p.lambda = ell;
  p.gamma = 1.0;
  p.form = form;
  return p;
}

// Which of (ell, v0) the parameter vector holds.
struct Layout {
  bool ell_free = true, v0_free = true;
  double ell = 0.0, v0 = 0.0;  // the fixed values
  double ell_of(const Eigen::VectorXd& p) const { return ell_free ? p(0) : ell; }
  double v0_of(const Eigen::VectorXd& p) const { return v0_free ? p(ell_free ? 1 : 0) : v0; }
};

struct WindowData {
  std::vector<double> x;
  Eigen::VectorXd y, s;
};

Eigen::VectorXd model_values(RtForm form, const WindowData& d, double Q, double L, double ell, double v0) {
  if (!(v0 > 0.0)) throw OutsideModelDomain("v0 <= 0");
  const continuum::RtProblem pb = problem_of(form, Q, L, v0, ell);
  Eigen::VectorXd m(static_cast<Eigen::Index>(d.x.size()));
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    const continuum::Root root = continuum::solve_rt(pb, d.x[i]);
    if (root.status != continuum::RootStatus::ok)
      throw OutsideModelDomain(fmt::format("x = {} is below the turning point of the {} form", d.x[i],
                                           continuum::to_string(form)));
    m(static_cast<Eigen::Index>(i)) = root.value;
  }
  return m;
}

Eigen::MatrixXd model_jacobian(RtForm form, const WindowData& d, double Q, double L, double ell, double v0,
                               const Layout& lay) {
  const Eigen::VectorXd R = model_values(form, d, Q, L, ell, v0);
  const auto n = R.size();
  const int k = (lay.ell_free ? 1 : 0) + (lay.v0_free ? 1 : 0);
  Eigen::MatrixXd J(n, k);
  const double s = form_sign(form), c = s * ell / L;
  for (Eigen::Index i = 0; i < n; ++i) {
    int col = 0;
    if (lay.ell_free) {
      double dR_dell;
      if (form == RtForm::conservative) {
        dR_dell = Q / (v0 * L);
      } else {
        // rho + c ln rho = eta  =>  d rho/dc = -rho ln rho/(rho + c); c = s ell/L, R = rho Q/v0
        const double rho = R(i) * v0 / Q;
        dR_dell = (Q / v0) * (s / L) * (-rho * std::log(rho) / (rho + c));
      }
      J(i, col++) = dR_dell;
    }
    if (lay.v0_free) J(i, col) = -R(i) / v0;
  }
  return J;
}

FitResult run_fit(RtForm form, const WindowData& d, const RtFitSetup& setup, const Layout& lay,
                  double ell_start, double v0_start) {
  NonlinearProblem pb;
  pb.y = d.y;
  pb.sigma = d.s;
  std::vector<double> start;
  if (lay.ell_free) {
    start.push_back(ell_start);
    pb.names.push_back("ell");
  }
  if (lay.v0_free) {
    start.push_back(v0_start);
    pb.names.push_back("v0");
  }
  pb.start = Eigen::Map<const Eigen::VectorXd>(start.data(), static_cast<Eigen::Index>(start.size()));
  const double Q = setup.Q, L = setup.L;
  pb.model = [&d, form, Q, L, lay](const Eigen::VectorXd& p) {
    return model_values(form, d, Q, L, lay.ell_of(p), lay.v0_of(p));
  };
  pb.jacobian = [&d, form, Q, L, lay](const Eigen::VectorXd& p) {
    return model_jacobian(form, d, Q, L, lay.ell_of(p), lay.v0_of(p), lay);
  };
  return fit_nonlinear(pb, setup.options);
}

}  // namespace

std::string_view to_string(RtFitStatus s) {
  switch (s) {
    case RtFitStatus::ok:
      return "ok";
    case RtFitStatus::at_lambda_bound:
      return "at_lambda_bound";
    case RtFitStatus::no_solution:
      return "no_solution";
    case RtFitStatus::not_converged:
      return "not_converged";
  }
  return "?";
}

std::vector<continuum::Root> rt_model_profile(RtForm form, const std::vector<double>& x, double Q, double L,
                                              double v0, double ell) {
  const continuum::RtProblem pb = problem_of(form, Q, L, v0, ell);
  std::vector<continuum::Root> out;
  out.reserve(x.size());
  for (const double xi : x) out.push_back(continuum::solve_rt(pb, xi));
  return out;
}

double rt_transform(RtForm form, double R, double Q, double L, double v0, double ell) {
  const double A = ell * Q / (v0 * L);
  switch (form) {
    case RtForm::paper:
      return R > 0.0 ? R + A * std::log(R * v0 / Q) : kNaN;
    case RtForm::minus:
      return R > 0.0 ? R - A * std::log(R * v0 / Q) : kNaN;
    case RtForm::conservative:
      return R - A;
  }
  return kNaN;
}

RtFormFit fit_rt_form(RtForm form, const std::vector<double>& x, const std::vector<double>& R,
                      const std::vector<double>& sigma_R, const RtFitSetup& setup) {
  if (!(setup.Q > 0.0) || !(setup.L > 0.0) || !std::isfinite(setup.Q) || !std::isfinite(setup.L))
    throw std::invalid_argument("fit_rt_form: Q and L must be positive");
  if (!(setup.gamma.value > 0.0) || !(setup.gamma.error >= 0.0))
    throw std::invalid_argument("fit_rt_form: gamma must be positive with a non-negative error");
  if (!setup.fit_v0 && !(setup.v0 > 0.0))
    throw std::invalid_argument("fit_rt_form: fit_v0 = false needs a positive v0");
  const std::vector<int> idx = profile_window("fit_rt_form", x, R, sigma_R, setup.x_lo, setup.x_hi, 3, true);

  WindowData d;
  const auto n = static_cast<Eigen::Index>(idx.size());
  d.y.resize(n);
  d.s.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto j = static_cast<std::size_t>(idx[static_cast<std::size_t>(i)]);
    d.x.push_back(x[j]);
    d.y(i) = R[j];
    d.s(i) = sigma_R[j];
  }
  double v0_start = setup.v0;
  if (!(v0_start > 0.0)) {  // R = b x with b = Q/(v0 L): the lambda = 0 limit of every form
    const LinearFit b = fit_proportional(d.x, std::vector<double>(d.y.data(), d.y.data() + n),
                                         std::vector<double>(d.s.data(), d.s.data() + n));
    v0_start = setup.Q / (b.parameters(0) * setup.L);
    if (!(v0_start > 0.0) || !std::isfinite(v0_start))
      throw std::invalid_argument("fit_rt_form: R(x) does not rise with x; no start for v0");
  }

  RtFormFit out;
  out.form = form;
  Layout lay;
  lay.v0_free = setup.fit_v0;
  lay.v0 = setup.v0;
  // ell = 0 is inside every form's domain (R = Q x/(v0 L)), so the fit always starts from a valid point.
  out.fit = run_fit(form, d, setup, lay, 0.0, v0_start);
  out.status = RtFitStatus::ok;
  double ell = out.fit.parameters(0);

  if (out.fit.status == FitStatus::not_stationary && out.fit.rejected_outside_domain > 0) {
    out.status = RtFitStatus::no_solution;
  } else if (!out.fit.ok()) {
    out.status = RtFitStatus::not_converged;
  }
  const bool at_bound = setup.sign == LambdaSign::non_negative && ell < 0.0;
  if (at_bound) {
    Layout bound = lay;
    bound.ell_free = false;
    bound.ell = 0.0;
    out.status = RtFitStatus::at_lambda_bound;
    ell = 0.0;
    if (bound.v0_free) {
      out.fit = run_fit(form, d, setup, bound, 0.0, v0_start);
      if (!out.fit.ok()) out.status = RtFitStatus::not_converged;
    } else {  // nothing left to fit: chi2 of R = Q x/(v0 L) at the fixed v0
      const Eigen::VectorXd m = model_values(form, d, setup.Q, setup.L, 0.0, setup.v0);
      out.fit = FitResult{};
      out.fit.chi2 = ((m - d.y).cwiseQuotient(d.s)).squaredNorm();
      out.fit.points = static_cast<int>(n);
      out.fit.dof = static_cast<int>(n);
      out.fit.aic = out.fit.chi2;
      out.fit.message = "lambda at its bound 0 and v0 fixed: nothing fitted";
    }
  }

  // The summary.
  const Eigen::VectorXd& p = out.fit.parameters;
  const bool ell_fitted = !at_bound;
  out.ell = ell_fitted ? out.fit.measurement(0) : Measurement{0.0, kNaN};
  const double v0 = setup.fit_v0 ? p(ell_fitted ? 1 : 0) : setup.v0;
  const double v0_err = setup.fit_v0 ? out.fit.error(ell_fitted ? 1 : 0) : 0.0;
  out.v0 = {v0, v0_err};
  const double g = setup.gamma.value;
  out.lambda = {g * ell, std::hypot(g * out.ell.error, ell * setup.gamma.error)};
  {  // A = ell Q/(v0 L): first order in (ell, v0) with their covariance
    const double A = ell * setup.Q / (v0 * setup.L);
    double var = kNaN;
    if (ell_fitted) {
      const double dA_dell = setup.Q / (v0 * setup.L), dA_dv0 = -A / v0;
      var = dA_dell * dA_dell * out.fit.covariance(0, 0);
      if (setup.fit_v0)
        var += dA_dv0 * dA_dv0 * out.fit.covariance(1, 1) + 2.0 * dA_dell * dA_dv0 * out.fit.covariance(0, 1);
    }
    out.A = {A, std::sqrt(var)};
  }
  out.k = 1 + (setup.fit_v0 ? 1 : 0);
  out.points = static_cast<int>(n);
  out.chi2 = out.fit.chi2;
  out.dof = out.points - out.k;
  out.aic = out.chi2 + 2.0 * out.k;
  out.turning_point_x = continuum::rt_turning_point_x(problem_of(form, setup.Q, setup.L, v0, ell));
  // Pressed against the turning point: within t standard errors of ell the first point of the window has no
  // solution. t = 1 makes the fit no_solution (its Gaussian error would reach where the form does not exist);
  // t = 3 is noted.
  auto within = [&](double t) {
    for (const double e : {ell - t * out.ell.error, ell + t * out.ell.error})
      if (continuum::rt_turning_point_x(problem_of(form, setup.Q, setup.L, v0, e)) >= d.x.front())
        return true;
    return false;
  };
  bool near_turning_point = false;
  if (ell_fitted && out.status == RtFitStatus::ok) {
    if (within(1.0))
      out.status = RtFitStatus::no_solution;
    else
      near_turning_point = within(3.0);
  }

  const std::string form_name(continuum::to_string(form));
  switch (out.status) {
    case RtFitStatus::ok:
      out.message =
          fmt::format("{}: lambda/gamma = {:.6g} +- {:.2g}", form_name, out.ell.value, out.ell.error);
      if (near_turning_point)
        out.message += fmt::format(
            "; within 3 standard errors the turning point x* = {:.6g} reaches the window "
            "(x = {:.6g}): the error is not Gaussian",
            out.turning_point_x, d.x.front());
      break;
    case RtFitStatus::at_lambda_bound:
      out.message = fmt::format(
          "{}: the best fit wants lambda < 0; restricted to lambda >= 0 it is lambda = 0", form_name);
      break;
    case RtFitStatus::no_solution:
      out.message = fmt::format(
          "{}: no solution: the best fit is pressed against the turning point x* = {:.6g} (window starts at "
          "x = {:.6g}; within one standard error of lambda, or at the edge of the domain, the first point "
          "has "
          "no solution): the form would need points below its turning point ({} trial steps rejected)",
          form_name, out.turning_point_x, d.x.front(), out.fit.rejected_outside_domain);
      break;
    case RtFitStatus::not_converged:
      out.message = fmt::format("{}: the fit did not converge: {}", form_name, out.fit.message);
      break;
  }

  // The transform and the model on the window.
  const std::vector<continuum::Root> model = rt_model_profile(form, d.x, setup.Q, setup.L, v0, ell);
  const double A = ell * setup.Q / (v0 * setup.L), s = form_sign(form);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double Ri = d.y(i);
    out.x.push_back(d.x[u]);
    out.R.push_back(Ri);
    out.R_err.push_back(d.s(i));
    out.R_model.push_back(model[u].status == continuum::RootStatus::ok ? model[u].value : kNaN);
    out.R_t.push_back(rt_transform(form, Ri, setup.Q, setup.L, v0, ell));
    out.R_t_err.push_back(form == RtForm::conservative ? d.s(i)
                          : Ri > 0.0                   ? std::abs(1.0 + s * A / Ri) * d.s(i)
                                                       : kNaN);
    out.R_t_line.push_back(setup.Q * d.x[u] / (v0 * setup.L));
  }
  return out;
}

std::vector<RtFormFit> fit_rt_forms(const std::vector<double>& x, const std::vector<double>& R,
                                    const std::vector<double>& sigma_R, const RtFitSetup& setup) {
  std::vector<RtFormFit> out;
  for (const RtForm form : {RtForm::paper, RtForm::minus, RtForm::conservative})
    out.push_back(fit_rt_form(form, x, R, sigma_R, setup));
  return out;
}

}  // namespace silofill::compare
