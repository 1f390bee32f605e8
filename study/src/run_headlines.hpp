// Internal: the headline numbers of a run, each the fit on all members with the bootstrap standard error
// beside the fit's own: theta_rep_deg, gamma, v0, a, the three lambda forms and r (in the order of the
// bootstrap's estimates, compare/bootstrap.hpp), then the two the lattice's outer slope gives.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "silofill/compare/study.hpp"
#include "silofill/lattice/ensemble.hpp"

namespace silofill::study {

struct Headline {
  std::string name, unit;
  compare::Measurement fit;  // value and the fit's (unscaled) error
  double bootstrap_se = std::numeric_limits<double>::quiet_NaN();
  int bootstrap_undefined = 0;
  compare::Measurement best() const {  // the error reported: bootstrap when there is one
    return {fit.value, std::isfinite(bootstrap_se) ? bootstrap_se : fit.error};
  }
};

// The study's headline numbers (the first eight).
std::vector<Headline> headlines(const compare::Study& st);

// Two derived values to compare with the paper's: the lattice's own slope of its outer region (what an
// angle of repose measures) and v0 along that slope. physics.md defines v as horizontal (diagonal moves
// count 1/2); if the paper's v0 = 0.9 is the speed along the surface, v0/cos(theta) is the number to set
// beside it. Appended to heads, which holds v0 third.
void add_outer_slope_headlines(std::vector<Headline>& heads, const lattice::EnsembleProfiles& ensemble);

// The headline called name; throws std::logic_error if there is none.
const Headline& headline_named(const std::vector<Headline>& heads, std::string_view name);

// The headline numbers a --target may name (NAME_err=VALUE).
const std::vector<std::string>& target_quantities();

// "0.3012 ± 0.0041", "0.3012" without an error, "—" for no value.
std::string fmt_value(double v, double e);

}  // namespace silofill::study
