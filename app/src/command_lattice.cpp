// `silofill lattice` and `silofill calibrate`: being written (issue 3).
#include "silofill/app/command_lattice.hpp"

#include <fmt/ostream.h>

namespace silofill::app {

int lattice_command(const LatticeOptions&, std::ostream&, std::ostream& err) {
  fmt::print(err, "silofill lattice: not implemented yet (issue 3)\n");
  return kExitFailure;
}

int calibrate_command(const CalibrateOptions&, std::ostream&, std::ostream& err) {
  fmt::print(err, "silofill calibrate: not implemented yet (issue 3)\n");
  return kExitFailure;
}

}  // namespace silofill::app
