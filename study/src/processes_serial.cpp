// The serial build: one process (processes.hpp).
#include "silofill/study/processes.hpp"

namespace silofill::study {

ProcessSession::ProcessSession(int&, char**&) {}
ProcessSession::~ProcessSession() = default;

Processes processes() { return {}; }

bool gather_members(std::vector<std::optional<lattice::MemberProfiles>>&, int) { return true; }

struct SharedCounter::Impl {
  int next = 0;
};
SharedCounter::SharedCounter() : impl_(std::make_unique<Impl>()) {}
SharedCounter::~SharedCounter() = default;
int SharedCounter::next() { return impl_->next++; }

void barrier() {}

LocalScope::LocalScope() = default;
LocalScope::~LocalScope() = default;

}  // namespace silofill::study
