// The MPI build (processes.hpp): members travel to rank 0 in the checkpoint encoding (member_io.hpp),
// which is exact bit for bit and checked on arrival.
#include <mpi.h>

#include <climits>
#include <iostream>
#include <stdexcept>
#include <string>

#include "silofill/lattice/member_io.hpp"
#include "silofill/study/processes.hpp"

namespace silofill::study {
namespace {

bool g_initialised = false;
int g_local_depth = 0;  // LocalScope
constexpr int kTagSize = 1, kTagBytes = 2;

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

}  // namespace

ProcessSession::ProcessSession(int& argc, char**& argv) {
  int provided = 0;
  // Members run on threads, but only the main thread calls MPI.
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  g_initialised = true;
  if (!processes().root()) std::cout.setstate(std::ios::badbit);
}

ProcessSession::~ProcessSession() {
  if (g_initialised) MPI_Finalize();
  g_initialised = false;
}

Processes processes() {
  Processes p;
  if (!g_initialised || g_local_depth > 0) return p;
  MPI_Comm_rank(MPI_COMM_WORLD, &p.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &p.size);
  return p;
}

bool gather_members(std::vector<std::optional<lattice::MemberProfiles>>& finished, int columns) {
  const Processes p = processes();
  if (p.size == 1) return true;
  const int members = static_cast<int>(finished.size());
  if (!p.root()) {
    const std::string bytes = lattice::encode_members(finished, columns);
    if (bytes.size() > static_cast<std::size_t>(INT_MAX))
      throw std::runtime_error("MPI: a rank's members exceed 2 GiB; use more ranks");
    const unsigned long long n = bytes.size();
    check(MPI_Send(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, kTagSize, MPI_COMM_WORLD), "MPI_Send");
    check(MPI_Send(bytes.data(), static_cast<int>(n), MPI_BYTE, 0, kTagBytes, MPI_COMM_WORLD), "MPI_Send");
    return false;
  }
  for (int r = 1; r < p.size; ++r) {
    unsigned long long n = 0;
    check(MPI_Recv(&n, 1, MPI_UNSIGNED_LONG_LONG, r, kTagSize, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Recv");
    if (n > static_cast<unsigned long long>(INT_MAX)) throw std::runtime_error("MPI: a rank sent over 2 GiB");
    std::string bytes(n, '\0');
    check(MPI_Recv(bytes.data(), static_cast<int>(n), MPI_BYTE, r, kTagBytes, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE),
          "MPI_Recv");
    std::vector<std::optional<lattice::MemberProfiles>> theirs =
        lattice::decode_members(bytes, members, columns);
    for (int m = 0; m < members; ++m)
      if (m % p.size == r && theirs[static_cast<std::size_t>(m)])
        finished[static_cast<std::size_t>(m)] = std::move(theirs[static_cast<std::size_t>(m)]);
  }
  for (int m = 0; m < members; ++m)
    if (!finished[static_cast<std::size_t>(m)])
      throw std::runtime_error("MPI: member " + std::to_string(m) + " did not arrive from rank " +
                               std::to_string(m % p.size));
  return true;
}

struct SharedCounter::Impl {
  MPI_Win window = MPI_WIN_NULL;
  int* value = nullptr;  // on rank 0
  int local = 0;         // without MPI (no session)
};

SharedCounter::SharedCounter() : impl_(std::make_unique<Impl>()) {
  if (!g_initialised) return;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const MPI_Aint bytes = rank == 0 ? static_cast<MPI_Aint>(sizeof(int)) : 0;
  check(MPI_Win_allocate(bytes, sizeof(int), MPI_INFO_NULL, MPI_COMM_WORLD, &impl_->value, &impl_->window),
        "MPI_Win_allocate");
  if (rank == 0) *impl_->value = 0;
  MPI_Barrier(MPI_COMM_WORLD);  // the counter is 0 before anyone takes from it
  check(MPI_Win_lock_all(0, impl_->window), "MPI_Win_lock_all");
}

SharedCounter::~SharedCounter() {
  if (impl_->window == MPI_WIN_NULL) return;
  MPI_Win_unlock_all(impl_->window);
  MPI_Win_free(&impl_->window);
}

int SharedCounter::next() {
  if (impl_->window == MPI_WIN_NULL) return impl_->local++;
  const int one = 1;
  int taken = 0;
  check(MPI_Fetch_and_op(&one, &taken, MPI_INT, 0, 0, MPI_SUM, impl_->window), "MPI_Fetch_and_op");
  check(MPI_Win_flush(0, impl_->window), "MPI_Win_flush");
  return taken;
}

void barrier() {
  if (g_initialised) MPI_Barrier(MPI_COMM_WORLD);
}

LocalScope::LocalScope() { ++g_local_depth; }
LocalScope::~LocalScope() { --g_local_depth; }

}  // namespace silofill::study
