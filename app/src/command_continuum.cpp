// `silofill continuum` and `silofill bench continuum`: not yet implemented (issue 4).
#include "silofill/app/command_continuum.hpp"

#include <fmt/ostream.h>

namespace silofill::app {

int continuum_command(const ContinuumOptions&, std::ostream&, std::ostream& err) {
  fmt::print(err, "silofill continuum: not implemented yet (issue 4)\n");
  return kExitFailure;
}

int continuum_bench_command(const ContinuumBenchOptions&, std::ostream&, std::ostream& err) {
  fmt::print(err, "silofill bench continuum: not implemented yet (issue 4)\n");
  return kExitFailure;
}

}  // namespace silofill::app
