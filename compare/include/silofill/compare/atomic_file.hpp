// Outputs are never half-written: the content goes to a temporary file beside the target, which is flushed
// and then renamed over it (rename is atomic within one file system).
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string_view>

namespace silofill::compare {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `content` to `path` atomically; creates missing parent directories. Throws OutputError.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// Lets `produce` write the file itself (e.g. an external program) to the temporary path it is given, then
// renames it into place; if `produce` throws or leaves no file, the target is untouched and the temporary
// removed.
void produce_file_atomically(const std::filesystem::path& path,
                             const std::function<void(const std::filesystem::path& temporary)>& produce);

}  // namespace silofill::compare
