#include "bench_lattice_outputs.hpp"

#include <fmt/format.h>

#include <cmath>

#include "silofill/study/build_info.hpp"
#include "silofill/study/support.hpp"

namespace silofill::study {

using nlohmann::ordered_json;

namespace {

using compare::ErrorLaw;

ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json law_json(const ErrorLaw& law) {
  return {{"points", law.points},
          {"exponent", number(law.exponent.value)},
          {"exponent_err", number(law.exponent.error)},
          {"chi2", number(law.chi2)},
          {"degrees_of_freedom", law.degrees_of_freedom},
          {"coefficient", number(law.coefficient)}};
}

}  // namespace

compare::ProfileTable bench_points_table(const BenchResults& r, const std::vector<std::string>& header,
                                         int bootstrap) {
  std::vector<BenchPoint> all = r.by_members;
  all.insert(all.end(), r.by_length.begin(), r.by_length.end());
  all.insert(all.end(), r.shifted.begin(), r.shifted.end());
  compare::ProfileTable t;
  t.comments = header;
  t.comments.push_back(fmt::format(
      "error versus time: axis 'members' = one ensemble grown 4, 8, ... {} members (seconds cumulative), "
      "'length' = {} members at {} x lattice.particles, otherwise a systematic variant on {} members; "
      "seconds = lattice wall time on {} threads; *_err = the error silofill run reports ({} bootstrap "
      "resamples)",
      r.max_members, r.length_members, fmt::join(r.lengths, ", "), r.systematic_members, r.threads,
      bootstrap));
  std::vector<std::string> axis;
  std::vector<double> members, particles;
  for (const BenchPoint& p : all) {
    axis.push_back(p.axis);
    members.push_back(p.members);
    particles.push_back(static_cast<double>(p.particles));
  }
  t.add_column("members", members);
  t.add_column("particles", particles);
  t.add_column("seconds", seconds_of(all));
  for (std::size_t k = 0; k < r.names.size(); ++k) {
    t.add_column(r.names[k], column(all, k, false));
    t.add_column(r.names[k] + "_err", column(all, k, true));
  }
  t.add_text_column("axis", axis);
  return t;
}

compare::ProfileTable bench_systematics_table(const BenchResults& r, const std::vector<std::string>& header) {
  compare::ProfileTable st;
  st.comments = header;
  st.comments.push_back(fmt::format(
      "systematic shifts: variant ({} members) - base ({} members); resolved when |shift| > 2 shift_err; "
      "size = |shift|, or |shift| + 2 shift_err when not resolved (an upper bound); takeover_seconds = the "
      "time at which the ensemble-size law c/sqrt(t) reaches size (a lower bound when not resolved)",
      r.systematic_members, r.base.members));
  std::vector<std::string> s_name, s_set, s_quantity;
  std::vector<double> s_base, s_base_err, s_variant, s_variant_err, s_shift, s_shift_err, s_resolved, s_size,
      s_takeover;
  for (std::size_t s = 0; s < r.shifted.size(); ++s)
    for (std::size_t k = 0; k < r.names.size(); ++k) {
      const compare::SystematicShift& x = r.shifts[s][k];
      s_name.push_back(r.systematics[s].name);
      s_set.push_back(fmt::format("{}", fmt::join(r.systematics[s].overrides, " ")));
      s_quantity.push_back(r.names[k]);
      s_base.push_back(r.base.m[k].value), s_base_err.push_back(r.base.m[k].error);
      s_variant.push_back(r.shifted[s].m[k].value), s_variant_err.push_back(r.shifted[s].m[k].error);
      s_shift.push_back(x.shift.value), s_shift_err.push_back(x.shift.error);
      s_resolved.push_back(x.resolved ? 1 : 0), s_size.push_back(x.size),
          s_takeover.push_back(x.takeover_seconds);
    }
  st.add_column("base", s_base);
  st.add_column("base_err", s_base_err);
  st.add_column("variant", s_variant);
  st.add_column("variant_err", s_variant_err);
  st.add_column("shift", s_shift);
  st.add_column("shift_err", s_shift_err);
  st.add_column("resolved", s_resolved);
  st.add_column("size", s_size);
  st.add_column("takeover_seconds", s_takeover);
  st.add_text_column("systematic", s_name);
  st.add_text_column("quantity", s_quantity);
  st.add_text_column("set", s_set);
  return st;
}

ordered_json bench_lattice_json(const BenchResults& r, const std::string& command_line, int bootstrap) {
  ordered_json j;
  j["silofill"] = {{"version", version()}, {"git", git_describe()}, {"command", command_line}};
  j["scene"] = {{"name", r.scene.name}, {"source", r.scene.source}, {"seed", r.scene.lattice.seed}};
  j["parameters"] = resolved_parameters_json(r.scene);
  j["threads"] = r.threads;
  j["bootstrap"] = bootstrap;
  j["lattice_seconds_per_member"] = r.by_members.back().seconds / r.by_members.back().members;
  j["analysis_seconds"] = r.analysis_seconds;
  for (std::size_t k = 0; k < r.names.size(); ++k) {
    ordered_json q;
    q["ensemble_size_law"] = law_json(r.law_members[k]);
    q["run_length_law"] = law_json(r.law_length[k]);
    q["base"] = {{"members", r.base.members},
                 {"value", number(r.base.m[k].value)},
                 {"err", number(r.base.m[k].error)}};
    ordered_json sys = ordered_json::array();
    for (std::size_t s = 0; s < r.shifts.size(); ++s) {
      const compare::SystematicShift& x = r.shifts[s][k];
      sys.push_back({{"name", r.systematics[s].name},
                     {"set", r.systematics[s].overrides},
                     {"shift", number(x.shift.value)},
                     {"shift_err", number(x.shift.error)},
                     {"resolved", x.resolved},
                     {"size", number(x.size)},
                     {"takeover_seconds", number(x.takeover_seconds)},
                     {"takeover_is_lower_bound", !x.resolved}});
    }
    q["systematics"] = sys;
    j["quantities"][r.names[k]] = q;
  }
  j["notes"] = r.notes;
  return j;
}

}  // namespace silofill::study
