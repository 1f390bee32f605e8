#include "silofill/compare/bounded_read.hpp"

#include <fmt/format.h>

#include <fstream>

namespace silofill::compare {

std::string read_file_bounded(const std::filesystem::path& path, std::size_t max_bytes,
                              std::string_view what) {
  std::error_code ec;
  // A directory opens fine as an ifstream on Linux and then reads as empty: test it explicitly.
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "cannot read (a directory)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot read");
  std::string text;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw InputError(path, fmt::format("more than {} MiB, far more than a {} holds; is it the right file?",
                                         max_bytes >> 20, what));
  }
  if (in.bad()) throw InputError(path, "cannot read (an I/O error)");
  return text;
}

}  // namespace silofill::compare
