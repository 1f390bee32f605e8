// Internal: what the commands that run ensembles share: the thread count, the command line written into
// their outputs and the progress line.
#pragma once

#include <optional>
#include <string>

namespace silofill::study {

// The command line without the options that cannot change results (--threads), so that outputs made
// with different thread counts are byte-identical.
std::string result_relevant_command_line(const std::string& command_line);

// The --threads value, or one worker per hardware thread.
int thread_count(const std::optional<int>& requested);

// A progress line with an ETA on stderr when stderr is a terminal (silent otherwise). Thread-safe.
class Progress {
 public:
  explicit Progress(std::string what);
  void operator()(int done, int total);

 private:
  std::string what_;
  bool enabled_;
  double start_;
};

}  // namespace silofill::study
