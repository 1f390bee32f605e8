// Internal: what `silofill bench lattice` measured (command_bench_lattice.hpp), handed to the writers of
// its tables, its figure and its JSON: the points of the three series, the base of the systematic shifts,
// the fitted error laws and the shifts against them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "silofill/compare/error_time.hpp"
#include "silofill/compare/nonlinear_fit.hpp"
#include "silofill/scene/scene.hpp"

namespace silofill::study {

struct Systematic {
  std::string name;
  std::vector<std::string> overrides;  // --set texts
};

struct BenchPoint {
  std::string axis;  // "members", "length" or a systematic's name
  int members = 0;
  std::int64_t particles = 0;
  double seconds = 0;                   // lattice wall time of the point's members
  std::vector<compare::Measurement> m;  // one per quantity
};

struct BenchResults {
  scene::Scene scene;
  std::vector<std::string> names;  // the quantities: r (a mixture only), theta_rep_deg, v0
  std::vector<Systematic> systematics;
  int max_members = 0, length_members = 0, systematic_members = 0;
  std::vector<double> lengths;  // the run lengths, in lattice.particles
  int threads = 1;
  std::vector<BenchPoint> by_members, by_length, shifted;  // shifted: one per systematic
  BenchPoint base;  // the first systematic_members members of the growing ensemble
  std::vector<compare::ErrorLaw> law_members, law_length;     // one per quantity
  std::vector<std::vector<compare::SystematicShift>> shifts;  // [systematic][quantity]
  std::vector<std::string> notes;
  double analysis_seconds = 0;
};

// Quantity k's values (error = false) or standard errors of each point; the points' seconds and members.
std::vector<double> column(const std::vector<BenchPoint>& pts, std::size_t k, bool error);
std::vector<double> seconds_of(const std::vector<BenchPoint>& pts);
std::vector<int> members_of(const std::vector<BenchPoint>& pts);

}  // namespace silofill::study
