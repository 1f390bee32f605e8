#include "silofill/study/lattice_checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include "silofill/compare/atomic_file.hpp"
#include "silofill/compare/bounded_read.hpp"
#include "silofill/lattice/member_io.hpp"

namespace silofill::study {

using scene::resolved_parameters;
using scene::Scene;

namespace {

std::atomic<bool> g_stop{false};  // lock-free: safe to set from a signal handler
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_stop_signal(int) { g_stop.store(true); }
int g_depth = 0;  // nested StopSignals (reproduce around each run) share the flag; only the outer resets it

// The file's bytes, bounded; its problems as a CheckpointError without the path (the caller adds it).
std::string read_all(const std::filesystem::path& p, std::size_t max_bytes, std::string_view what) {
  try {
    return compare::read_file_bounded(p, max_bytes, what);
  } catch (const compare::InputError& e) {
    throw lattice::CheckpointError(e.reason());
  }
}

}  // namespace

StopSignal::StopSignal() {
  if (g_depth++ == 0) g_stop.store(false);
  previous_int_ = std::signal(SIGINT, on_stop_signal);
  previous_term_ = std::signal(SIGTERM, on_stop_signal);
}

StopSignal::~StopSignal() {
  --g_depth;
  std::signal(SIGINT, previous_int_ == SIG_ERR ? SIG_DFL : previous_int_);
  std::signal(SIGTERM, previous_term_ == SIG_ERR ? SIG_DFL : previous_term_);
}

const std::atomic<bool>& StopSignal::flag() const { return g_stop; }
void StopSignal::raise_for_tests() { g_stop.store(true); }

std::filesystem::path checkpoint_dir(const std::filesystem::path& out_dir) { return out_dir / "checkpoint"; }

void write_resume_file(const std::filesystem::path& out_dir, const std::vector<std::string>& args) {
  nlohmann::ordered_json j;
  j["format"] = "silofill-resume 1";
  j["args"] = args;
  j["cwd"] = std::filesystem::current_path().string();
  j["meaning"] =
      "the arguments of the interrupted command; `silofill resume DIR` runs it again and skips the "
      "members in members.bin";
  std::filesystem::create_directories(checkpoint_dir(out_dir));
  compare::write_file_atomically(checkpoint_dir(out_dir) / "resume.json", j.dump(2) + "\n");
}

ResumeCommand parse_resume_file(std::string_view text) {
  const nlohmann::json j =
      nlohmann::json::parse(text);  // throws nlohmann::json::exception (a std::exception)
  if (!j.is_object() || j.value("format", "") != "silofill-resume 1")
    throw std::runtime_error("format is not \"silofill-resume 1\"");
  ResumeCommand c;
  c.args = j.at("args").get<std::vector<std::string>>();
  c.cwd = j.at("cwd").get<std::string>();
  static constexpr std::string_view kResumable[] = {"lattice", "continuum", "run", "reproduce"};
  if (c.args.empty() ||
      std::find(std::begin(kResumable), std::end(kResumable), c.args.front()) == std::end(kResumable))
    throw std::runtime_error("args: not a `silofill lattice`, `continuum`, `run` or `reproduce` command");
  return c;
}

std::optional<ResumeCommand> read_resume_file(const std::filesystem::path& out_dir, std::ostream& err) {
  const std::filesystem::path file = checkpoint_dir(out_dir) / "resume.json";
  if (!std::filesystem::exists(file)) {
    err << fmt::format("silofill resume: {}: no checkpoint here (expected {})\n", out_dir.string(),
                       file.string());
    return std::nullopt;
  }
  try {
    return parse_resume_file(read_all(file, compare::kMaxTextInputBytes, "resume.json"));
  } catch (const std::exception& e) {
    err << fmt::format("silofill resume: {}: unusable checkpoint: {}\n", file.string(), e.what());
    return std::nullopt;
  }
}

std::string checkpoint_binding(const Scene& scene) {
  std::string text;  // "key=value\n" of every resolved parameter
  for (const auto& [key, value] : resolved_parameters(scene))
    if (key != "scene.source") text += key + "=" + value + "\n";
  return fmt::format("scene {:016x}", lattice::fnv1a(text));
}

void write_member_checkpoint(const std::filesystem::path& out_dir,
                             const std::vector<std::optional<lattice::MemberProfiles>>& members, int columns,
                             const std::string& binding) {
  std::filesystem::create_directories(checkpoint_dir(out_dir));
  compare::write_file_atomically(checkpoint_dir(out_dir) / "members.bin",
                                 lattice::encode_members(members, columns, binding));
}

std::vector<std::optional<lattice::MemberProfiles>> read_member_checkpoint(
    const std::filesystem::path& out_dir, int members, int columns, const std::string& binding) {
  const std::filesystem::path file = checkpoint_dir(out_dir) / "members.bin";
  if (!std::filesystem::exists(file)) return std::vector<std::optional<lattice::MemberProfiles>>(members);
  try {
    return lattice::decode_members(read_all(file, compare::kMaxCheckpointInputBytes, "member checkpoint"),
                                   members, columns, binding);
  } catch (const lattice::CheckpointError& e) {
    throw lattice::CheckpointError(file.string() + ": " + e.what());
  }
}

void remove_checkpoint(const std::filesystem::path& out_dir) {
  std::filesystem::remove_all(checkpoint_dir(out_dir));
}

}  // namespace silofill::study
