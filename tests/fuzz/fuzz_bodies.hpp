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

}  // namespace silofill::fuzz
