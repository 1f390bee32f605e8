// The lattice ensemble of a command with checkpoints and clean stops (issue 8), shared by `silofill
// lattice`, `run` and `reproduce`: members already in DIR/checkpoint/ are not run again, a checkpoint is
// written after every `checkpoint_every` finished members, and SIGINT/SIGTERM abandon the running members
// (within lattice::kStopCheckSteps steps; they run again on resume), write the checkpoint and resume.json,
// and end the command with kExitInterrupted.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "silofill/lattice/ensemble.hpp"

namespace silofill::study {

struct EnsembleCheckpoints {
  std::string who;                   // "silofill lattice", for the messages
  std::filesystem::path dir;         // the run's output directory (its checkpoint/ holds members.bin)
  std::filesystem::path resume_dir;  // where resume.json goes (the command's own DIR)
  std::vector<std::string> args;     // the command's arguments for resume.json (empty: none written)
  int checkpoint_every = 0;
  bool resume = false;           // read DIR/checkpoint/members.bin first
  bool resume_optional = false;  // with resume: no checkpoint is not an error (the run starts afresh)
  std::string binding;           // checkpoint_binding of the scene: members.bin of another run is refused
};

// The ensemble's profiles; or the exit code (kExitInterrupted, or kExitBadInput for an unusable
// checkpoint, with its message on err) in `code` and an empty result. Across MPI processes
// (processes.hpp) each rank runs its share, and only rank 0 gets the profiles: the others get an empty
// result with code kExitOk, and their command ends there, writing nothing.
std::optional<lattice::EnsembleProfiles> run_checkpointed_ensemble(const lattice::LatticeParams& params,
                                                                   int threads, const EnsembleCheckpoints& c,
                                                                   std::ostream& err, int& code);

}  // namespace silofill::study
