#include "run_support.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

namespace silofill::study {

int thread_count(const std::optional<int>& requested) {
  if (requested) return *requested;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::string result_relevant_command_line(const std::string& command_line) {
  std::istringstream in(command_line);
  std::string word, out;
  while (in >> word) {
    // Options that do not change the results: the thread count, checkpointing, resuming.
    if (word == "--threads" || word == "--checkpoint-every") {
      in >> word;
      continue;
    }
    if (word.rfind("--threads=", 0) == 0 || word.rfind("--checkpoint-every=", 0) == 0 || word == "--resume")
      continue;
    out += (out.empty() ? "" : " ") + word;
  }
  return out;
}

namespace {
double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
std::mutex progress_mutex;
}  // namespace

Progress::Progress(std::string what)
    : what_(std::move(what)), enabled_(::isatty(STDERR_FILENO) != 0), start_(now_seconds()) {}

void Progress::operator()(int done, int total) {
  if (!enabled_) return;
  std::lock_guard lock(progress_mutex);
  const double elapsed = now_seconds() - start_;
  const double eta = done > 0 ? elapsed * (total - done) / done : 0.0;
  fmt::print(stderr, "\r{}: {}/{} members, {:.0f} s elapsed, ETA {:.0f} s   {}", what_, done, total, elapsed,
             eta, done == total ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace silofill::study
