#include "silofill/study/output_directory.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "silofill/compare/atomic_file.hpp"
#include "silofill/study/processes.hpp"
#include "silofill/study/support.hpp"

namespace silofill::study {
namespace fs = std::filesystem;
namespace {

bool g_replace = false;
constexpr const char* kRecordDir = ".silofill";

std::string family_of(const std::string& command) { return command == "plan" ? "run" : command; }

// Seconds since the Unix epoch.
double seconds_of(fs::file_time_type t) {
  return std::chrono::duration<double>(std::chrono::file_clock::to_sys(t).time_since_epoch()).count();
}

// One command's record in DIR/.silofill/<command>.json.
struct Record {
  std::string command;
  bool ended = false;
  double started = 0;
  std::vector<std::string> outputs;  // top-level entries of DIR it wrote
};

std::vector<Record> read_records(const fs::path& dir) {
  std::vector<Record> records;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / kRecordDir, ec)) {
    if (e.path().extension() != ".json") continue;
    const auto j = read_json_file(e.path());
    if (!j || !j->contains("command") || !(*j)["command"].is_string()) continue;
    Record r;
    r.command = (*j)["command"].get<std::string>();
    r.ended = j->value("state", "") == "ended";
    r.started = j->value("started", 0.0);
    if (j->contains("outputs") && (*j)["outputs"].is_array())
      for (const auto& o : (*j)["outputs"])
        if (o.is_string()) r.outputs.push_back(o.get<std::string>());
    records.push_back(std::move(r));
  }
  return records;
}

fs::path record_path(const fs::path& dir, const std::string& command) {
  std::string name = command;
  std::replace(name.begin(), name.end(), ' ', '-');
  return dir / kRecordDir / (name + ".json");
}

void write_record(const fs::path& dir, const Record& r) {
  nlohmann::ordered_json j;
  j["command"] = r.command;
  j["state"] = r.ended ? "ended" : "running";
  j["started"] = r.started;
  j["outputs"] = r.outputs;
  compare::write_file_atomically(record_path(dir, r.command), j.dump(2) + "\n");
}

// The top-level entries of DIR (its record directory aside).
std::vector<fs::path> entries_of(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename() != kRecordDir) out.push_back(e.path());
  return out;
}

// What a record's run wrote: its list, or — for a run that died before writing it — every entry changed
// since its start.
std::vector<fs::path> outputs_of(const fs::path& dir, const Record& r) {
  std::vector<fs::path> out;
  if (r.ended) {
    for (const std::string& name : r.outputs)
      if (fs::path(name).filename() == name && name != kRecordDir && name != "." && name != "..")
        out.push_back(dir / name);
    return out;
  }
  std::error_code ec;
  for (const fs::path& p : entries_of(dir))
    if (seconds_of(fs::last_write_time(p, ec)) >= r.started) out.push_back(p);
  return out;
}

void remove_outputs(const fs::path& dir, const Record& r) {
  std::error_code ec;
  for (const fs::path& p : outputs_of(dir, r)) fs::remove_all(p, ec);
  fs::remove(record_path(dir, r.command), ec);
}

// Why `command` may not write into DIR, whose records are `records`; nothing if it may.
std::optional<std::string> refusal(const fs::path& dir, const std::string& command,
                                   const std::vector<Record>& records) {
  for (const Record& r : records) {
    if (family_of(r.command) == family_of(command) || g_replace) continue;
    return fmt::format(
        "{} holds the outputs of `silofill {}`; `silofill {}` would leave them beside its own (expected "
        "another --out, or --replace to remove them first)",
        dir.string(), r.command, command);
  }
  return std::nullopt;
}

}  // namespace

void set_replace_outputs(bool replace) { g_replace = replace; }

OutputDirectory::OutputDirectory(fs::path dir, std::string command, int lock_fd, double started)
    : dir_(std::move(dir)), command_(std::move(command)), lock_fd_(lock_fd), started_(started) {}

OutputDirectory::OutputDirectory(OutputDirectory&& o) noexcept
    : dir_(std::move(o.dir_)), command_(std::move(o.command_)), lock_fd_(o.lock_fd_), started_(o.started_) {
  o.lock_fd_ = -1;
}

OutputDirectory::~OutputDirectory() {
  if (lock_fd_ < 0) return;
  try {
    Record r{command_, true, started_, {}};
    for (const Record& old : read_records(dir_))
      if (old.command == command_) r.outputs = old.outputs;  // a resumed run keeps what it wrote before
    std::set<std::string> names(r.outputs.begin(), r.outputs.end());
    std::error_code ec;
    for (const fs::path& p : entries_of(dir_))
      if (seconds_of(fs::last_write_time(p, ec)) >= started_) names.insert(p.filename().string());
    r.outputs.assign(names.begin(), names.end());
    write_record(dir_, r);
  } catch (const std::exception&) {
    // The record is a convenience for the next run; failing to write it must not end this one badly.
  }
  ::close(lock_fd_);  // releases the flock
}

std::optional<OutputDirectory> claim_output_directory(const fs::path& dir, const std::string& command,
                                                      ClaimMode mode, std::ostream& err) {
  const auto refuse = [&](const std::string& why) {
    fmt::print(err, "silofill {}: --out: {}\n", command, why);
    return std::nullopt;
  };
  if (dir.empty()) return refuse("an empty path (expected a directory)");
  // Under MPI only rank 0 writes outputs (processes.hpp): the other ranks hold an empty claim.
  if (!processes().root()) return OutputDirectory(dir, command, -1, 0);
  std::error_code ec;
  const fs::path absolute = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  if (absolute == absolute.root_path())
    return refuse(
        fmt::format("{} is the root of the filesystem (expected a directory of its own)", dir.string()));
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    return refuse(fmt::format("{} exists and is not a directory", dir.string()));
  const bool had_records = fs::is_directory(dir / kRecordDir, ec);
  // A checkpoint copied into a directory of its own resumes there (issue 17 item 7); its binding to the
  // run that wrote it is the guard (lattice_checkpoint.hpp).
  const bool copied_checkpoint = mode != ClaimMode::fresh && fs::is_directory(dir / "checkpoint", ec);
  if (!had_records && !copied_checkpoint && fs::is_directory(dir, ec) && !entries_of(dir).empty())
    return refuse(fmt::format(
        "{} is not empty and holds no silofill run; silofill never deletes what it did not write (expected "
        "a new or empty directory)",
        dir.string()));
  fs::create_directories(dir / kRecordDir, ec);
  if (ec) return refuse(fmt::format("cannot create {}: {}", dir.string(), ec.message()));

  const int fd = ::open((dir / kRecordDir / "lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return refuse(fmt::format("cannot open {}", (dir / kRecordDir / "lock").string()));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return refuse(fmt::format(
        "{} is in use by another silofill run (expected one run per directory at a time)", dir.string()));
  }
  const std::vector<Record> records = read_records(dir);
  if (const auto why = refusal(dir, command, records)) {
    ::close(fd);
    return refuse(*why);
  }
  for (const Record& r : records) {
    const bool same = r.command == command;
    if ((same && mode == ClaimMode::fresh) || (!same && family_of(r.command) != family_of(command)))
      remove_outputs(dir, r);
  }
  // The start is the record's own file time, on the filesystem's clock that the outputs' times use.
  Record mine{command, false, 0, {}};
  for (const Record& r : records)
    if (r.command == command && mode != ClaimMode::fresh) mine = r, mine.ended = false;
  write_record(dir, mine);
  const double now = seconds_of(fs::last_write_time(record_path(dir, command), ec));
  if (mode == ClaimMode::fresh || mine.started == 0) {
    mine.started = now;
    write_record(dir, mine);
  }
  return OutputDirectory(dir, command, fd, now);
}

}  // namespace silofill::study
