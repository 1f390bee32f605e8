// Reading a whole input file with a bound on its size (issue 17 item 4: `silofill check /dev/zero` read
// without end). Every file silofill reads back — scenes, sweeps, checkpoints, its own CSV and JSON — goes
// through here, with the bound of its kind.
#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace silofill::compare {

// what() is "PATH: REASON"; reason() alone, for a diagnostic that names the file itself.
class InputError : public std::runtime_error {
 public:
  InputError(const std::filesystem::path& path, std::string reason)
      : std::runtime_error(path.string() + ": " + reason), reason_(std::move(reason)) {}
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

// Bounds by kind of file: far above any file silofill writes or ships, far below what exhausts memory.
inline constexpr std::size_t kMaxTextInputBytes = std::size_t{16} << 20;       // scene, sweep, resume.json
inline constexpr std::size_t kMaxTableInputBytes = std::size_t{512} << 20;     // CSV, summary.json
inline constexpr std::size_t kMaxCheckpointInputBytes = std::size_t{8} << 30;  // members.bin

// The file's bytes. Throws InputError "PATH: cannot read" for a directory or an unreadable file, and
// "PATH: more than N MiB (a WHAT is far smaller); is it the right file?" once it passes max_bytes — without
// reading further, so a device or a pipe that never ends is refused too.
std::string read_file_bounded(const std::filesystem::path& path, std::size_t max_bytes,
                              std::string_view what);

}  // namespace silofill::compare
