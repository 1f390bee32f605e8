// `silofill rt`: R_t(x) from the command line, CSV on stdout with the header line x,R,status.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

#include "silofill/app/commands.hpp"
#include "silofill/continuum/rt_equation.hpp"
#include "silofill/study/output_header.hpp"

namespace silofill::app {

using study::provenance_lines;
namespace {

constexpr double kMaxValidatedKappa = 1e3;

struct BadOption {
  std::string option, message;
};

double parse_double(const std::string& text, const std::string& option) {
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size())
    throw BadOption{option, fmt::format("'{}' is not a number", text)};
  return v;
}

// "a:b:n" -> n points from a to b inclusive, linearly or geometrically spaced.
std::vector<double> parse_range(const std::string& spec, const std::string& option, bool geometric) {
  const auto c1 = spec.find(':'), c2 = spec.find(':', c1 == std::string::npos ? c1 : c1 + 1);
  if (c1 == std::string::npos || c2 == std::string::npos)
    throw BadOption{option, fmt::format("'{}' is not of the form a:b:n", spec)};
  const double a = parse_double(spec.substr(0, c1), option);
  const double b = parse_double(spec.substr(c1 + 1, c2 - c1 - 1), option);
  const double n_real = parse_double(spec.substr(c2 + 1), option);
  if (!(n_real >= 1 && n_real <= 1e8 && n_real == std::floor(n_real)))
    throw BadOption{option, fmt::format("n = {} must be an integer in [1, 1e8]", spec.substr(c2 + 1))};
  if (geometric && !(a > 0 && b > 0)) throw BadOption{option, "a geometric range needs a > 0 and b > 0"};
  const auto n = static_cast<long>(n_real);
  std::vector<double> xs;
  for (long i = 0; i < n; ++i) {
    const double t = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
    xs.push_back(i == n - 1 ? b : geometric ? a * std::pow(b / a, t) : a + (b - a) * t);
  }
  return xs;
}

// "a,b,c" -> {a, b, c}; an empty entry (",," or an empty list) is an error, not a silent zero or a skip.
std::vector<double> parse_list(const std::string& list, const std::string& option) {
  std::vector<double> xs;
  for (std::size_t from = 0;;) {
    const std::size_t comma = std::min(list.find(',', from), list.size());
    const std::string entry = list.substr(from, comma - from);
    if (entry.empty())
      throw BadOption{option,
                      fmt::format("'{}' has an empty entry (expected comma-separated numbers)", list)};
    xs.push_back(parse_double(entry, option));
    if (comma == list.size()) return xs;
    from = comma + 1;
  }
}

void require(bool ok, const std::string& option, const std::string& message) {
  if (!ok) throw BadOption{option, message};
}

}  // namespace

int rt_command(const RtOptions& o, std::ostream& out, std::ostream& err) {
  std::vector<double> xs;
  try {
    require(std::isfinite(o.Q) && o.Q > 0, "--Q",
            fmt::format("{} must be > 0 (the feed, particles per step)", o.Q));
    require(std::isfinite(o.L) && o.L > 0, "--L", fmt::format("{} must be > 0 (the silo width)", o.L));
    require(std::isfinite(o.v0) && o.v0 > 0, "--v0",
            fmt::format("{} must be > 0 (the rolling velocity)", o.v0));
    require(std::isfinite(o.gamma) && o.gamma > 0, "--gamma", fmt::format("{} must be > 0", o.gamma));
    require(std::isfinite(o.lambda), "--lambda", fmt::format("{} must be finite", o.lambda));
    const int sources = o.x.has_value() + o.range.has_value() + o.logrange.has_value();
    require(sources == 1, "--x", "give exactly one of --x, --range, --logrange");
    xs = o.x       ? parse_list(*o.x, "--x")
         : o.range ? parse_range(*o.range, "--range", false)
                   : parse_range(*o.logrange, "--logrange", true);
    // solve_log_equation is validated for |c| = |kappa| <= 1e3 (continuum/log_equation.hpp); beyond it the
    // answer would be a number nobody has checked (lambda = -1e300 gave R = 3.9e300 as "ok").
    const double kappa = o.lambda / (o.L * o.gamma);
    require(std::abs(kappa) <= kMaxValidatedKappa, "--lambda",
            fmt::format("|lambda/(L gamma)| = {:.3g} is outside the range the R_t solver is validated for "
                        "(at most {:g})",
                        std::abs(kappa), kMaxValidatedKappa));
    for (double x : xs)
      require(
          std::isfinite(x) && x > 0 && x <= o.L, "--x",
          fmt::format("x = {} is outside (0, L] = (0, {}] (x = 0 is the far wall, never evaluated)", x, o.L));
  } catch (const BadOption& bad) {
    fmt::print(err, "silofill rt: {}: {}\n", bad.option, bad.message);
    return kExitBadInput;
  }

  const continuum::RtProblem problem{o.Q, o.L, o.v0, o.lambda, o.gamma, o.form};
  if (o.comments) {
    for (const std::string& line : provenance_lines(o.command_line)) fmt::print(out, "# {}\n", line);
    fmt::print(out, "# Q = {:.17g}\n# L = {:.17g}\n# v0 = {:.17g}\n# lambda = {:.17g}\n# gamma = {:.17g}\n",
               o.Q, o.L, o.v0, o.lambda, o.gamma);
    fmt::print(out, "# form = {}\n# kappa = lambda/(L gamma) = {:.17g}\n# turning point x* = {:.17g}\n",
               continuum::to_string(o.form), problem.kappa(), continuum::rt_turning_point_x(problem));
  }
  fmt::print(out, "x,R,status\n");
  for (double x : xs) {
    const continuum::Root R = continuum::solve_rt(problem, x);
    if (R.status == continuum::RootStatus::ok)
      fmt::print(out, "{:.17g},{:.17g},ok\n", x, R.value);
    else
      fmt::print(out, "{:.17g},nan,no_solution\n", x);
  }
  return kExitOk;
}

}  // namespace silofill::app
