#include "bench_lattice_results.hpp"

namespace silofill::study {

std::vector<double> column(const std::vector<BenchPoint>& pts, std::size_t k, bool error) {
  std::vector<double> v;
  for (const BenchPoint& p : pts) v.push_back(error ? p.m[k].error : p.m[k].value);
  return v;
}

std::vector<double> seconds_of(const std::vector<BenchPoint>& pts) {
  std::vector<double> v;
  for (const BenchPoint& p : pts) v.push_back(p.seconds);
  return v;
}

std::vector<int> members_of(const std::vector<BenchPoint>& pts) {
  std::vector<int> v;
  for (const BenchPoint& p : pts) v.push_back(p.members);
  return v;
}

}  // namespace silofill::study
