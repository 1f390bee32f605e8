// Internal: the sweep file of `silofill sweep` (issue 9): a grid of scenes, one base scene with overrides
// for every point and one axis per swept key.
//
//   [sweep]
//   name = "psi"                         # the sweep's name (default: the file's stem)
//   description = "r against psi"
//   scene = "../scenes/mixture-B.toml"   # relative to the sweep file; default: the run default
//   set = ["lattice.members=16"]         # overrides for every point (as --set)
//   bootstrap = 50                       # resamples per point (0: none)
//   against = "psi"                      # the plots' and trend fits' x: an axis key, "psi" (theta_up -
//                                        # theta_dn, rad) or "q_ratio" (Q_dn/Q_up); default: the first axis
//
//   [[axis]]
//   key = "lattice.mu_dn"                # any scene key, as for --set
//   values = [0.073, 0.1, 0.152]         # numbers or strings
//
//   [[axis]]                             # keys that move together: one array of values per point
//   key = ["lattice.mu_dn", "mixture.theta_dn_deg"]
//   values = [[0.073, 28.07], [0.1, 36.66]]
//
// The grid is the Cartesian product of the axes, the last axis varying fastest.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "silofill/scene/scene.hpp"

namespace silofill::study {

struct SweepAxis {
  std::vector<std::string> keys;                    // "lattice.mu_dn" (several: linked keys)
  std::vector<std::vector<std::string>> values;     // per point of the axis, one per key, as after "key="
  std::vector<double> numbers;                      // the first key's values as numbers (NaN for a string)
  int line = 1;                                     // of the axis's key in the sweep file
  std::string key() const { return keys.front(); }  // the axis's name in the summary and the plots
  std::string label(std::size_t i) const;           // "k1=v1, k2=v2" of the i-th value
};

struct SweepSpec {
  std::filesystem::path file;
  std::string name, description;
  std::optional<std::filesystem::path> scene;  // resolved; empty: the run default (mixture-small)
  std::vector<std::string> set;
  std::vector<int> set_lines;
  int bootstrap = 50;
  std::vector<SweepAxis> axes;
  std::string against;  // resolved: an axis key, "psi" or "q_ratio"
};

// The quantities a sweep can be plotted against besides its axes' keys, from each point's scene.
inline const std::vector<std::string>& derived_sweep_variables() {
  static const std::vector<std::string> v{"psi", "q_ratio"};
  return v;
}

struct SweepPoint {
  int index = 0;
  std::vector<int> at;                 // the value index on each axis
  std::vector<std::string> overrides;  // spec.set (less the keys an axis sets), then one per axis key
  std::vector<int> override_lines;     // the sweep file's line of each override
  std::string label;                   // "lattice.mu_dn=0.1, lattice.epsilon=0.25"

  // The sweep file's line of the loader's --set index (1-based), for a problem of that override.
  int line_of_override(int override_index) const;
};

// Reads and checks a sweep file; every problem as a Diagnostic (FILE:LINE:COL: key: what, expected).
std::optional<SweepSpec> load_sweep(const std::filesystem::path& file,
                                    std::vector<scene::Diagnostic>& problems);

std::vector<SweepPoint> sweep_points(const SweepSpec& spec);

}  // namespace silofill::study
