// Internal: one output directory, one run (issue 17 items 8 and 9). Every command that writes into --out
// claims the directory first and holds the claim until it ends:
// - '' and a filesystem root are refused;
// - DIR/.silofill/lock is locked (flock) for the life of the claim, so a second silofill run into the same
//   DIR at the same time is refused instead of interleaving its files with the first's;
// - DIR must hold no other command's outputs: a DIR that is not empty and holds no record of a silofill
//   run is refused (silofill never deletes what it did not write), and a DIR with the outputs of another
//   command (`lattice` into the DIR of a `run`) is refused unless the user passed --replace;
// - what the same command wrote there before (listed in DIR/.silofill/<command>.json, or everything
//   changed since its start if it died) is removed first, so that no stale file stays beside new ones —
//   except on resume, which continues that run (also from a checkpoint/ copied into a directory of its own).
// `run` and `plan` are one family: a targeted run keeps the plan.json of its plan (docs/accuracy.md).
// Under MPI only rank 0 claims (the others write nothing). docs/reliability.md lists the tests.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

namespace silofill::study {

enum class ClaimMode {
  fresh,     // a new run: the command's earlier outputs in DIR are removed
  resume,    // `silofill resume`: DIR holds the run to continue; nothing is removed
  continue_  // `silofill sweep`: a rerun continues the points not done; nothing is removed
};

// --replace: a DIR with another command's outputs is cleared instead of refused (set by the command line).
void set_replace_outputs(bool replace);

class OutputDirectory {
 public:
  OutputDirectory(OutputDirectory&&) noexcept;
  OutputDirectory& operator=(OutputDirectory&&) = delete;
  OutputDirectory(const OutputDirectory&) = delete;
  ~OutputDirectory();  // records what the command wrote, then unlocks

  const std::filesystem::path& path() const { return dir_; }

 private:
  friend std::optional<OutputDirectory> claim_output_directory(const std::filesystem::path&,
                                                               const std::string&, ClaimMode, std::ostream&);
  OutputDirectory(std::filesystem::path dir, std::string command, int lock_fd, double started);
  std::filesystem::path dir_;
  std::string command_;
  int lock_fd_ = -1;
  double started_ = 0;  // seconds since the epoch, file clock
};

// Claims DIR for `command` ("lattice", "run", ...); a message naming DIR and what to do on err, and
// nothing, if it cannot (the command then exits with kExitBadInput).
std::optional<OutputDirectory> claim_output_directory(const std::filesystem::path& dir,
                                                      const std::string& command, ClaimMode mode,
                                                      std::ostream& err);

}  // namespace silofill::study
