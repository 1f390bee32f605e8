// Internal: DIR/reanalysis.json of `silofill run`, what `silofill compare DIR` needs beside the member tables
// (member_table.hpp) to rebuild the scene exactly as the run had it: the scene's source text (the file's
// contents, or the compiled-in text of a built-in scene), its source name, the --set overrides, the members
// and seed the run ended with (--members, --seed, a targeted run's last round), the bootstrap resamples, and
// the run's checkpoint_binding (lattice_checkpoint.hpp): the digest of every resolved parameter, which the
// rebuilt scene must match.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace silofill::study {

inline constexpr const char* kReanalysisFile = "reanalysis.json";

struct ReanalysisRecord {
  std::string scene_text;
  std::string source;  // scene.source, as the loader was given it
  std::vector<std::string> overrides;
  int members = 0;
  std::uint64_t seed = 0;
  int bootstrap = 0;
  std::string binding;
};

struct ReanalysisRecordError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void write_reanalysis_record(const std::filesystem::path& dir, const ReanalysisRecord& record);
// Throws ReanalysisRecordError ("FILE: what is wrong (expected ...)").
ReanalysisRecord read_reanalysis_record(const std::filesystem::path& dir);

}  // namespace silofill::study
