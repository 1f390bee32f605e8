#include "silofill/compare/consistency.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace silofill::compare {

ConsistencyRow consistency_row(std::string relation, std::string first_name, Measurement first,
                               std::string second_name, Measurement second) {
  ConsistencyRow r{std::move(relation), std::move(first_name), std::move(second_name), first, second,
                   std::numeric_limits<double>::quiet_NaN(), "no estimate"};
  const double s = std::sqrt(first.error * first.error + second.error * second.error);
  if (!(std::isfinite(first.value) && std::isfinite(second.value) && std::isfinite(s) && s > 0)) return r;
  r.pull = (first.value - second.value) / s;
  const double a = std::abs(r.pull);
  r.verdict = a < 2 ? "holds" : a < 3 ? "tension" : "fails";
  return r;
}

std::string consistency_markdown(const std::vector<ConsistencyRow>& rows) {
  auto shown = [](const Measurement& m) {
    if (!std::isfinite(m.value)) return std::string("—");
    return std::isfinite(m.error) ? fmt::format("{:.4g} ± {:.2g}", m.value, m.error)
                                  : fmt::format("{:.4g}", m.value);
  };
  std::string md = "| relation | first | value | second | value | pull (σ) | verdict |\n";
  md += "|---|---|---|---|---|---|---|\n";
  for (const ConsistencyRow& r : rows)
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", r.relation, r.first_name, shown(r.first),
                      r.second_name, shown(r.second),
                      std::isfinite(r.pull) ? fmt::format("{:+.2f}", r.pull) : "—", r.verdict);
  return md;
}

}  // namespace silofill::compare
