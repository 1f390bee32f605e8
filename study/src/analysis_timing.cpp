#include "analysis_timing.hpp"

namespace silofill::study {

void add_analysis_timing(nlohmann::ordered_json& t, const compare::Study& st) {
  using nlohmann::ordered_json;
  t["continuum_seconds"] = st.overlay.seconds;
  t["joint_fit_seconds"] = st.joint.seconds;
  if (!st.joint.forms.empty()) {
    t["joint_fit_forms"] = ordered_json::object();
    for (const compare::JointFormFit& f : st.joint.forms)
      t["joint_fit_forms"][f.name] = {{"seconds", f.seconds}, {"solves", f.solves}};
  }
  if (!st.overlay.cost.points.empty()) {
    t["continuum_cost"] = ordered_json::array();
    for (const compare::CostPoint& c : st.overlay.cost.points)
      t["continuum_cost"].push_back({{"N", c.N}, {"seconds", c.seconds}, {"error", c.error}});
  }
}

}  // namespace silofill::study
