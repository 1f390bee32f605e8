#include "silofill/compare/atomic_file.hpp"

#include <unistd.h>

#include <fstream>
#include <string>
#include <system_error>

namespace silofill::compare {
namespace fs = std::filesystem;

namespace {

fs::path temporary_beside(const fs::path& path) {
  fs::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  return tmp;
}

void ensure_parent(const fs::path& path) {
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  if (ec) throw OutputError("cannot create directory " + path.parent_path().string() + ": " + ec.message());
}

void rename_into_place(const fs::path& tmp, const fs::path& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw OutputError("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
  }
}

}  // namespace

void write_file_atomically(const fs::path& path, std::string_view content) {
  produce_file_atomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError("cannot open " + tmp.string() + " for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) throw OutputError("cannot write " + tmp.string());
  });
}

void produce_file_atomically(const fs::path& path, const std::function<void(const fs::path&)>& produce) {
  ensure_parent(path);
  const fs::path tmp = temporary_beside(path);
  try {
    produce(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  if (!fs::exists(tmp, ec)) throw OutputError("no output was produced for " + path.string());
  rename_into_place(tmp, path);
}

}  // namespace silofill::compare
