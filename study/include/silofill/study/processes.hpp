// The processes an ensemble is shared among (issue 9). In an MPI build (SILOFILL_MPI, the preset "mpi")
// started by `mpirun -np N`, the N ranks run the members with index % N == rank, and rank 0 gathers them
// and writes every output; the other ranks write nothing. Each member is a pure function of (params,
// index), and rank 0 combines them in member order, so the outputs are byte-identical to a one-process
// run. The serial build (the default) links none of MPI: one process, rank 0 of 1.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "silofill/lattice/observables.hpp"

namespace silofill::study {

// Initialises MPI for the life of the program (a no-op in the serial build); on ranks other than 0 it
// silences std::cout, so that a command's report is printed once.
class ProcessSession {
 public:
  ProcessSession(int& argc, char**& argv);
  ~ProcessSession();
  ProcessSession(const ProcessSession&) = delete;
  ProcessSession& operator=(const ProcessSession&) = delete;
};

struct Processes {
  int rank = 0, size = 1;
  bool root() const { return rank == 0; }
  bool mine(int member) const { return member % size == rank; }
};
Processes processes();  // rank 0 of 1 without a session, or in the serial build

// Rank 0: fills `finished` with every other rank's members (those it ran itself stay) and returns true.
// Other ranks: send their members to rank 0 and return false. Throws std::runtime_error when a member is
// missing afterwards or the bytes do not decode.
bool gather_members(std::vector<std::optional<lattice::MemberProfiles>>& finished, int columns);

// For work handed out one piece at a time (the points of `silofill sweep`): every rank calls next() when it
// is free and gets the next unclaimed index, 0, 1, 2, ... (an atomic counter on rank 0: dynamic load
// balancing without a master that does no work). Construct and destroy on every rank together.
class SharedCounter {
 public:
  SharedCounter();
  ~SharedCounter();
  SharedCounter(const SharedCounter&) = delete;
  SharedCounter& operator=(const SharedCounter&) = delete;
  int next();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

void barrier();  // every rank waits for every other (no-op for one process)

// While one exists, processes() is rank 0 of 1: work a rank does on its own (one sweep point) does not
// share its ensemble with the other ranks, which are busy with their own.
class LocalScope {
 public:
  LocalScope();
  ~LocalScope();
  LocalScope(const LocalScope&) = delete;
  LocalScope& operator=(const LocalScope&) = delete;
};

}  // namespace silofill::study
