#include "checkpointed_ensemble.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <functional>

#include "run_support.hpp"
#include "silofill/lattice/member_io.hpp"
#include "silofill/study/lattice_checkpoint.hpp"
#include "silofill/study/processes.hpp"
#include "silofill/study/support.hpp"

namespace silofill::study {

std::optional<lattice::EnsembleProfiles> run_checkpointed_ensemble(const lattice::LatticeParams& params,
                                                                   int threads, const EnsembleCheckpoints& c,
                                                                   std::ostream& err, int& code) {
  Progress progress(c.who + ": lattice");
  lattice::EnsembleControl control;
  const Processes procs = processes();
  if (procs.size > 1) {
    // Every rank would write the same checkpoint files; across ranks a run is not checkpointed.
    if (c.checkpoint_every > 0 || c.resume) {
      if (procs.root())
        fmt::print(err,
                   "{}: --checkpoint-every and resume are not available across {} MPI processes (run "
                   "with one process to checkpoint)\n",
                   c.who, procs.size);
      code = kExitBadInput;
      return std::nullopt;
    }
    control.assigned = [procs](int m) { return procs.mine(m); };
    int mine = 0;
    for (int m = 0; m < params.members; ++m) mine += procs.mine(m);
    fmt::print(err, "{}: MPI rank {} of {} runs {} of {} members\n", c.who, procs.rank, procs.size, mine,
               params.members);
  }
  if (c.resume && (!c.resume_optional || std::filesystem::exists(checkpoint_dir(c.dir) / "members.bin"))) {
    try {
      control.finished = read_member_checkpoint(c.dir, params.members, params.columns, c.binding);
    } catch (const lattice::CheckpointError& e) {
      fmt::print(err, "{}: cannot resume: {}\n", c.who, e.what());
      code = kExitBadInput;
      return std::nullopt;
    }
  }
  const StopSignal stop;
  control.stop = &stop.flag();
  int since_checkpoint = 0;
  control.member_done = [&](int) {  // under the ensemble's lock
    if (c.checkpoint_every > 0 && ++since_checkpoint >= c.checkpoint_every) {
      since_checkpoint = 0;
      write_member_checkpoint(c.dir, control.finished, params.columns, c.binding);
    }
  };
  if (c.checkpoint_every > 0 && !c.args.empty()) write_resume_file(c.resume_dir, c.args);
  try {
    lattice::run_members(params, threads, control, std::ref(progress));
  } catch (const lattice::Interrupted& stopped) {
    if (procs.size > 1) {
      fmt::print(err, "{}: {} (MPI rank {}); nothing written\n", c.who, stopped.what(), procs.rank);
      code = kExitInterrupted;
      return std::nullopt;
    }
    if (!c.args.empty()) write_resume_file(c.resume_dir, c.args);
    write_member_checkpoint(c.dir, control.finished, params.columns, c.binding);
    fmt::print(err, "{}: {}; checkpoint in {}; continue with `silofill resume {}`\n", c.who, stopped.what(),
               checkpoint_dir(c.dir).string(), c.resume_dir.string());
    code = kExitInterrupted;
    return std::nullopt;
  }
  if (!gather_members(control.finished, params.columns)) {
    code = kExitOk;  // another rank's members are on their way to rank 0, which writes the outputs
    return std::nullopt;
  }
  std::vector<lattice::MemberProfiles> members;
  for (auto& m : control.finished) members.push_back(std::move(*m));
  code = kExitOk;
  return lattice::combine_members(params, std::move(members));
}

}  // namespace silofill::study
