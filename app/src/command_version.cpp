// `silofill version`: this build and the versions of the libraries it was compiled against.
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <gsl/gsl_version.h>
#include <sundials/sundials_config.h>
#include <toml++/toml.h>

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <boost/version.hpp>
#include <nlohmann/json.hpp>

#include "silofill/app/commands.hpp"
#include "silofill/study/build_info.hpp"

namespace silofill::app {

using study::git_describe;
using study::version;

int version_command(std::ostream& out) {
  fmt::print(out, "silofill {} (git {})\n", version(), git_describe());
  fmt::print(out, "  SUNDIALS {}\n  GSL {}\n  Eigen {}.{}.{}\n  Boost {}.{}.{}\n", SUNDIALS_VERSION,
             GSL_VERSION, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION,
             BOOST_VERSION / 100000, BOOST_VERSION / 100 % 1000, BOOST_VERSION % 100);
  fmt::print(out, "  toml++ {}.{}.{}\n  CLI11 {}\n  fmt {}.{}.{}\n  nlohmann_json {}.{}.{}\n", TOML_LIB_MAJOR,
             TOML_LIB_MINOR, TOML_LIB_PATCH, CLI11_VERSION, FMT_VERSION / 10000, FMT_VERSION / 100 % 100,
             FMT_VERSION % 100, NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
             NLOHMANN_JSON_VERSION_PATCH);
  return kExitOk;
}

}  // namespace silofill::app
