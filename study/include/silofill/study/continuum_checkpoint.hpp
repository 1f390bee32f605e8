// The checkpoint of a `silofill continuum` run (issue 8): DIR/checkpoint/continuum.json holds the state at
// the last segment boundary (continuum::pde::RunCheckpoint) as JSON whose numbers round-trip exactly, and
// DIR/checkpoint/resume.json the command (lattice_checkpoint.hpp). A resumed run equals an uninterrupted one
// with the same --checkpoint-every, byte for byte.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "silofill/continuum/pde/run.hpp"

namespace silofill::study {

std::string encode_continuum_checkpoint(const continuum::pde::RunCheckpoint& c);
// Throws std::runtime_error saying what is wrong.
continuum::pde::RunCheckpoint decode_continuum_checkpoint(std::string_view text);

void write_continuum_checkpoint(const std::filesystem::path& out_dir, const continuum::pde::RunCheckpoint& c);
// Throws std::runtime_error naming the file.
continuum::pde::RunCheckpoint read_continuum_checkpoint(const std::filesystem::path& out_dir);

}  // namespace silofill::study
