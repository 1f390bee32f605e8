#include "fuzz_bodies.hpp"

#include <unistd.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "silofill/compare/profile_table.hpp"
#include "silofill/lattice/member_io.hpp"
#include "silofill/scene/scene.hpp"
#include "silofill/study/continuum_checkpoint.hpp"
#include "silofill/study/lattice_checkpoint.hpp"

namespace silofill::fuzz {

std::string scene_loader(std::string_view data) {
  const std::size_t nul = data.find('\0');
  const std::string_view text = data.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string_view::npos) {
    std::string_view rest = data.substr(nul + 1);
    while (!rest.empty()) {
      const std::size_t eol = rest.find('\n');
      overrides.emplace_back(rest.substr(0, eol));
      if (eol == std::string_view::npos) break;
      rest.remove_prefix(eol + 1);
    }
  }
  try {
    const scene::LoadResult r = scene::load_scene_text(text, "fuzz.toml", overrides);
    if (r.scene.has_value() == !r.problems.empty()) return "a scene and problems together, or neither";
    for (const scene::Diagnostic& d : r.problems) {
      if (d.message.empty()) return "a diagnostic without a message";
      if (d.line < 1 || d.column < 1) return "a diagnostic without a position: " + d.format();
      if (d.file.empty()) return "a diagnostic without a file: " + d.format();
    }
    if (r.scene) {
      // Every resolved parameter has a key (a text value such as scene.description may be empty).
      for (const auto& [key, value] : scene::resolved_parameters(*r.scene))
        if (key.empty()) return "a resolved parameter without a key";
    }
  } catch (const std::exception& e) {
    return std::string("an exception escaped the loader: ") + e.what();
  } catch (...) {
    return "a non-standard exception escaped the loader";
  }
  return {};
}

std::string csv_reader(std::string_view data) {
  try {
    const compare::ProfileTable t = compare::parse_csv(data, "fuzz.csv");
    if (t.numeric.size() != t.columns.size()) return "columns and data disagree";
    for (const auto& column : t.numeric)
      if (column.size() != t.numeric.front().size()) return "columns of different lengths";
  } catch (const std::runtime_error& e) {
    if (std::string_view(e.what()).rfind("fuzz.csv", 0) != 0)
      return std::string("an error that does not name the file: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("an unexpected exception: ") + e.what();
  }
  return {};
}

std::string resume_file(std::string_view data) {
  try {
    const study::ResumeCommand c = study::parse_resume_file(data);
    // The commands `silofill resume` continues (README): lattice, continuum, run and reproduce.
    const std::string_view first = c.args.empty() ? std::string_view() : std::string_view(c.args.front());
    if (first != "lattice" && first != "continuum" && first != "run" && first != "reproduce")
      return "accepted a command that `silofill resume` cannot continue";
  } catch (const std::exception&) {
    // nlohmann's parse and type errors and our own are all std::exception: a clear message, no crash.
  }
  return {};
}

std::string member_checkpoint(std::string_view data) {
  for (const auto& [members, columns] : {std::pair{3, 30}, std::pair{1, 1}}) {
    try {
      const auto m = lattice::decode_members(data, members, columns);
      if (static_cast<int>(m.size()) != members) return "decoded a different number of members";
      for (const auto& member : m)
        if (member && static_cast<int>(member->h.size()) != columns)
          return "accepted a profile of the wrong length";
    } catch (const lattice::CheckpointError&) {
    } catch (const std::exception& e) {
      return std::string("an unexpected exception: ") + e.what();
    }
  }
  return {};
}

std::string continuum_checkpoint(std::string_view data) {
  try {
    const continuum::pde::RunCheckpoint c = study::decode_continuum_checkpoint(data);
    if (c.samples.empty() || c.samples.back().t != c.t)
      return "accepted a checkpoint whose last sample is not at t";
    // What it accepts it writes back unchanged in meaning: a second round trip is the identity.
    if (study::encode_continuum_checkpoint(study::decode_continuum_checkpoint(
            study::encode_continuum_checkpoint(c))) != study::encode_continuum_checkpoint(c))
      return "the checkpoint does not round-trip";
  } catch (const std::exception&) {
  }
  return {};
}

namespace {

// A directory of its own for one input, removed afterwards.
struct ScratchDir {
  std::filesystem::path path;
  ScratchDir() {
    static int counter = 0;
    path = std::filesystem::temp_directory_path() /
           ("silofill-fuzz-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

void write_bytes(const std::filesystem::path& p, std::string_view bytes) {
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

std::string checkpoint_directory(std::string_view data) {
  const std::size_t nul = data.find('\0');
  const ScratchDir dir;
  const std::filesystem::path cp = study::checkpoint_dir(dir.path);
  std::filesystem::create_directories(cp);
  write_bytes(cp / "resume.json", data.substr(0, nul));
  if (nul != std::string_view::npos) write_bytes(cp / "members.bin", data.substr(nul + 1));
  try {
    std::ostringstream err;
    const std::optional<study::ResumeCommand> c = study::read_resume_file(dir.path, err);
    if (!c && err.str().find((cp / "resume.json").string()) == std::string::npos)
      return "a refused resume.json without its file name: " + err.str();
    if (c && c->args.empty()) return "accepted a resume.json without a command";
    const auto members = study::read_member_checkpoint(dir.path, 3, 30, "");
    if (members.size() != 3) return "read a different number of members";
    for (const auto& m : members)
      if (m && m->h.size() != 30) return "accepted a profile of the wrong length";
  } catch (const lattice::CheckpointError& e) {
    if (std::string_view(e.what()).find((cp / "members.bin").string()) == std::string_view::npos)
      return std::string("a refused members.bin without its file name: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("an unexpected exception: ") + e.what();
  }
  return {};
}

}  // namespace silofill::fuzz
