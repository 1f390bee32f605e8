// The bodies of the fuzz targets (issue 8): each takes arbitrary bytes, runs one reader of user input,
// and returns a description of any broken promise (empty: none). The libFuzzer entry points
// (fuzz_*.cpp, clang preset "fuzz") abort on a broken promise; the regression test
// (fuzz_regressions_test.cpp, every build) runs the seed corpus and every input a fuzzer ever broke.
//
// The promises: a reader never crashes, never lets an unexpected exception escape, and answers bad input
// with a diagnostic that names where (file, line, column) and what was expected.
#pragma once

#include <string>
#include <string_view>

namespace silofill::fuzz {

// Scene loader: the bytes up to the first NUL are a scene file; each line after it is a --set override.
std::string scene_loader(std::string_view data);

// CSV reader (compare::parse_csv): any text.
std::string csv_reader(std::string_view data);

// The checkpoints: resume.json (app::parse_resume_file) and members.bin (lattice::decode_members,
// read as an ensemble of 3 members of 30 columns, the seed's shape, and of 1 x 1).
std::string resume_file(std::string_view data);
std::string member_checkpoint(std::string_view data);

// The continuum checkpoint (app::decode_continuum_checkpoint).
std::string continuum_checkpoint(std::string_view data);

// A checkpoint directory as `silofill resume DIR` reads it (issue 17): the bytes up to the first NUL are
// DIR/checkpoint/resume.json, the rest DIR/checkpoint/members.bin, both written to a scratch DIR and read
// back through the file readers (app::read_resume_file, app::read_member_checkpoint as 3 members of 30
// columns): a refusal names the file, an acceptance has the shape asked for.
std::string checkpoint_directory(std::string_view data);

// The command line as a whole (issue 17; fuzz_command_line_body.cpp, in a library of its own since it
// links every command): the first byte picks the command (check, rt or theory: the ones that end in
// milliseconds whatever their input), each line up to the first NUL is one argument, and the bytes after
// it are a scene file that the argument "@scene" names. `theory` writes into a scratch --out with
// --no-plot; an input with its own --out, or a path (a '/'), is left alone. The promises: run_cli never
// throws and exits 0, or 2 with a message on stderr.
std::string command_line(std::string_view data);

}  // namespace silofill::fuzz
