// Internal: what `silofill sweep` collects from its points' summary.json files, and the products it makes
// of them (issue 9): DIR/summary.csv, DIR/sweep.png (every headline number against the sweep's x),
// DIR/r.png (r against x with the trend fits), DIR/validity.png (the validity map: the segment exponents
// r_k/r_mean over x/L against the sweep's x, and the relative spread) and DIR/report.md.
//
// The sweep's x is spec.against: an axis key (the value's index along the axis when the axis has a string
// value), or derived from each point's resolved scene: "psi" = theta_up - theta_dn (rad), "q_ratio" =
// Q_dn/Q_up. Points that differ only on the axes not plotted
// against form one series ("the other axes' values").
#pragma once

#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "sweep_spec.hpp"

namespace silofill::study {

struct SweepResults {
  std::vector<int> index;
  std::vector<std::string> status;
  std::vector<double> x;  // the sweep's x per point
  std::string x_label;    // its name in plots and reports ("... (value index)" for an axis of strings)
  std::vector<std::string> series;                    // the series label per point
  std::map<std::string, std::vector<double>> values;  // quantity and quantity_err, NaN where undefined
  std::vector<std::pair<double, double>> segments;    // the constancy segments' [x_lo, x_hi] / L
};

std::filesystem::path sweep_point_dir(const std::filesystem::path& dir, int index);

SweepResults collect_sweep(const std::filesystem::path& dir, const SweepSpec& spec,
                           const std::vector<SweepPoint>& points);

// Writes the products; prints "  wrote FILE" for each. Throws OutputError (atomic_file.hpp) on failure.
void write_sweep_products(const std::filesystem::path& dir, const std::string& command_line,
                          const SweepSpec& spec, const std::vector<SweepPoint>& points, std::ostream& out);

}  // namespace silofill::study
