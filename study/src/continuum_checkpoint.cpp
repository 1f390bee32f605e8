#include "silofill/study/continuum_checkpoint.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/bounded_read.hpp"
#include "silofill/study/lattice_checkpoint.hpp"

namespace silofill::study {
namespace {

using nlohmann::json;
namespace pde = continuum::pde;

// JSON numbers round-trip doubles exactly (nlohmann prints the shortest exact form); it has no NaN or
// infinity, so a state holding one is refused rather than silently altered.
double finite(double x, const char* what) {
  if (!std::isfinite(x)) throw std::runtime_error(std::string("checkpoint: ") + what + " is not finite");
  return x;
}

json sample_json(const pde::Sample& s) {
  return json::array({finite(s.t, "t"), finite(s.mass_rel_err, "mass_rel_err"),
                      finite(s.rise_residual, "rise"), finite(s.roll_residual, "roll"),
                      finite(s.R_min, "R_min"), finite(s.front_x, "front_x"), finite(s.R_at_L, "R_at_L"),
                      s.steps});
}

}  // namespace

std::string encode_continuum_checkpoint(const pde::RunCheckpoint& c) {
  json j;
  j["format"] = "silofill-continuum-checkpoint 1";
  j["t"] = finite(c.t, "t");
  for (double v : c.y) finite(v, "y");
  j["y"] = c.y;
  j["samples"] = json::array();
  for (const pde::Sample& s : c.samples) j["samples"].push_back(sample_json(s));
  const pde::SolverStats& st = c.stats;
  j["stats"] = {st.steps,         st.rhs_evals,        st.rhs_evals_implicit, st.jacobian_evals,
                st.linear_setups, st.error_test_fails, st.nonlinear_iters,    st.nonlinear_conv_fails};
  j["mass0"] = finite(c.mass0, "mass0");
  j["mass_balance_rel_err"] = finite(c.mass_balance_rel_err, "mass_balance_rel_err");
  j["R_min"] = finite(c.R_min, "R_min");
  j["t_steady"] = finite(c.t_steady, "t_steady");
  j["steady"] = c.steady;
  j["finite"] = c.finite;
  if (!c.layers.empty() || !c.buried_phi.empty()) {
    json layers = json::array();
    for (const std::vector<pde::Layer>& cell : c.layers) {
      json l = json::array();
      for (const pde::Layer& layer : cell)
        l.push_back(json::array({finite(layer.top, "a layer's top"), finite(layer.phi_up, "a layer's phi")}));
      layers.push_back(l);
    }
    for (double v : c.buried_phi) finite(v, "buried_phi");
    j["matrix"] = {{"layers", layers},
                   {"buried_phi", c.buried_phi},
                   {"up0", finite(c.up0, "up0")},
                   {"species_balance_rel_err", finite(c.species_balance_rel_err, "species_balance_rel_err")}};
  }
  return j.dump() + "\n";
}

pde::RunCheckpoint decode_continuum_checkpoint(std::string_view text) {
  const json j = json::parse(text);  // nlohmann's errors are std::exceptions with a position
  if (!j.is_object() || j.value("format", "") != "silofill-continuum-checkpoint 1")
    throw std::runtime_error("not a silofill continuum checkpoint (format)");
  pde::RunCheckpoint c;
  c.t = j.at("t").get<double>();
  c.y = j.at("y").get<std::vector<double>>();
  for (const json& s : j.at("samples")) {
    if (!s.is_array() || s.size() != 8) throw std::runtime_error("checkpoint: a sample is not 8 numbers");
    pde::Sample x;
    x.t = s[0].get<double>();
    x.mass_rel_err = s[1].get<double>();
    x.rise_residual = s[2].get<double>();
    x.roll_residual = s[3].get<double>();
    x.R_min = s[4].get<double>();
    x.front_x = s[5].get<double>();
    x.R_at_L = s[6].get<double>();
    x.steps = s[7].get<long>();
    c.samples.push_back(x);
  }
  const auto st = j.at("stats").get<std::vector<long>>();
  if (st.size() != 8) throw std::runtime_error("checkpoint: stats is not 8 counts");
  c.stats.steps = st[0];
  c.stats.rhs_evals = st[1];
  c.stats.rhs_evals_implicit = st[2];
  c.stats.jacobian_evals = st[3];
  c.stats.linear_setups = st[4];
  c.stats.error_test_fails = st[5];
  c.stats.nonlinear_iters = st[6];
  c.stats.nonlinear_conv_fails = st[7];
  c.mass0 = j.at("mass0").get<double>();
  c.mass_balance_rel_err = j.at("mass_balance_rel_err").get<double>();
  c.R_min = j.at("R_min").get<double>();
  c.t_steady = j.at("t_steady").get<double>();
  c.steady = j.at("steady").get<bool>();
  c.finite = j.at("finite").get<bool>();
  if (j.contains("matrix")) {
    const json& m = j.at("matrix");
    for (const json& cell : m.at("layers")) {
      std::vector<pde::Layer> layers;
      for (const json& l : cell) {
        if (!l.is_array() || l.size() != 2) throw std::runtime_error("checkpoint: a layer is not 2 numbers");
        layers.push_back({l[0].get<double>(), l[1].get<double>()});
      }
      c.layers.push_back(std::move(layers));
    }
    c.buried_phi = m.at("buried_phi").get<std::vector<double>>();
    c.up0 = m.at("up0").get<double>();
    c.species_balance_rel_err = m.at("species_balance_rel_err").get<double>();
    if (c.layers.size() != c.buried_phi.size())
      throw std::runtime_error("checkpoint: the stratigraphy and buried_phi differ in cells");
  }
  if (c.samples.empty() || c.samples.back().t != c.t)
    throw std::runtime_error("checkpoint: the last sample is not at the checkpoint's time");
  return c;
}

void write_continuum_checkpoint(const std::filesystem::path& out_dir, const pde::RunCheckpoint& c) {
  std::filesystem::create_directories(checkpoint_dir(out_dir));
  compare::write_file_atomically(checkpoint_dir(out_dir) / "continuum.json", encode_continuum_checkpoint(c));
}

pde::RunCheckpoint read_continuum_checkpoint(const std::filesystem::path& out_dir) {
  const std::filesystem::path file = checkpoint_dir(out_dir) / "continuum.json";
  const std::string text =
      compare::read_file_bounded(file, compare::kMaxTextInputBytes, "continuum checkpoint");
  try {
    return decode_continuum_checkpoint(text);
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
}

}  // namespace silofill::study
