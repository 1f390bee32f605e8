// The serial build: one process (processes.hpp).
#include "silofill/app/processes.hpp"

namespace silofill::app {

ProcessSession::ProcessSession(int&, char**&) {}
ProcessSession::~ProcessSession() = default;

Processes processes() { return {}; }

bool gather_members(std::vector<std::optional<lattice::MemberProfiles>>&, int) { return true; }

}  // namespace silofill::app
