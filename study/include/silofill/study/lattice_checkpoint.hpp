// Checkpoints and clean stops of `silofill lattice` (issue 8). DIR/checkpoint/ holds resume.json (the
// command's arguments, so that `silofill resume DIR` can run it again) and members.bin (the members
// finished so far, lattice/member_io.hpp, bound to the scene by checkpoint_binding). SIGINT and SIGTERM
// abandon the running members, write the checkpoint and end the command with exit code 130; the outputs
// are either complete or absent (they are written only at the end, each atomically). A run that completes
// removes its checkpoint.
#pragma once

#include <atomic>
#include <csignal>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "silofill/lattice/observables.hpp"
#include "silofill/scene/scene.hpp"

namespace silofill::study {

inline constexpr int kExitInterrupted = 130;

// Installs handlers for SIGINT and SIGTERM that set flag(); restores the previous handlers when destroyed.
class StopSignal {
 public:
  StopSignal();
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;
  const std::atomic<bool>& flag() const;
  static void raise_for_tests();  // sets the flag as a signal would

 private:
  using Handler = void (*)(int);
  Handler previous_int_, previous_term_;
};

std::filesystem::path checkpoint_dir(const std::filesystem::path& out_dir);
// The interrupted command: its arguments after `silofill` and the directory it ran in.
struct ResumeCommand {
  std::vector<std::string> args;
  std::filesystem::path cwd;
};
void write_resume_file(const std::filesystem::path& out_dir, const std::vector<std::string>& args);
// Empty, with a message on err, when there is no usable checkpoint.
std::optional<ResumeCommand> read_resume_file(const std::filesystem::path& out_dir, std::ostream& err);
// The same from the text of a resume.json (the fuzz target's entry); throws std::runtime_error.
ResumeCommand parse_resume_file(std::string_view text);
// What binds members.bin to the run that wrote it: a digest of every resolved parameter of the scene
// (the seed, the member count, the rules and every variant; not the file's path), "scene <16 hex digits>".
std::string checkpoint_binding(const scene::Scene& scene);
void write_member_checkpoint(const std::filesystem::path& out_dir,
                             const std::vector<std::optional<lattice::MemberProfiles>>& members, int columns,
                             const std::string& binding);
// Throws lattice::CheckpointError (what is wrong, with the file name) when the checkpoint is unusable or
// was written under another binding.
std::vector<std::optional<lattice::MemberProfiles>> read_member_checkpoint(
    const std::filesystem::path& out_dir, int members, int columns, const std::string& binding);
void remove_checkpoint(const std::filesystem::path& out_dir);

}  // namespace silofill::study
