// The study layer: what each command that runs a scene does, from the scene to its report. A command of
// app/ parses its options into one of these option structs and calls the one function beside it.
//
//   run (run.hpp)             scene -> lattice ensemble (a fixed member count, checkpointed, or grown to
//                             --target) -> analysis (compare::analyse: the fits, the bootstrap over members,
//                             model selection) -> continuum overlay with the fitted parameters -> figures ->
//                             report.md, summary.json, timing.json
//   plan (run.hpp)            a pilot ensemble -> the members and the time a targeted run will need
//   reproduce (run.hpp)       the paper's scenes, each through run -> a report across them
//   sweep (sweep.hpp)         a grid of scenes, each point through run, restartable, over MPI ranks -> the
//                             grid's tables, figures and report
//   bench lattice             one scene at growing ensembles, run lengths and systematic variants -> the
//     (bench_lattice.hpp)     standard error against time and where each systematic error takes over
//   lattice, calibrate        the lattice ensemble alone -> profiles, summary, snapshot; friction against
//     (lattice_run.hpp)       the angle of repose
//   continuum, bench          the surface-flow equations to the steady state -> profiles, approach,
//     continuum               summary; accuracy against time (continuum_run.hpp)
//
// What they stand on: the checkpoints and `silofill resume` (lattice_checkpoint.hpp,
// continuum_checkpoint.hpp), one output directory per run (output_directory.hpp), the provenance every
// output starts with (output_header.hpp, build_info.hpp) and the process model, serial or MPI ranks
// (processes.hpp). Exit codes: exit_codes.hpp.
#pragma once

#include "silofill/study/bench_lattice.hpp"
#include "silofill/study/continuum_run.hpp"
#include "silofill/study/exit_codes.hpp"
#include "silofill/study/lattice_run.hpp"
#include "silofill/study/run.hpp"
#include "silofill/study/sweep.hpp"
