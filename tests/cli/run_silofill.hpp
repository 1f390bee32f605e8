// Runs the built `silofill` binary as a user would, capturing stdout, stderr and the exit code.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace silofill::testing {

struct Invocation {
  int exit_code = -1;
  std::string out, err;
};

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("silofill-cli-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// How many times `needle` occurs in `text` (lines of a CSV, messages in a log).
inline int count_of(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t at = 0; (at = text.find(needle, at)) != std::string::npos; ++at) ++n;
  return n;
}

// `arguments` is appended to the binary path as shell text.
inline Invocation run_silofill(const std::string& arguments) {
  static int counter = 0;
  const auto base = std::filesystem::temp_directory_path() /
                    ("silofill-cli-capture-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  const std::string command = std::string(SILOFILL_BINARY) + " " + arguments + " >" + base.string() +
                              ".out 2>" + base.string() + ".err </dev/null";
  const int status = std::system(command.c_str());
  Invocation r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(base.string() + ".out");
  r.err = read_file(base.string() + ".err");
  std::filesystem::remove(base.string() + ".out");
  std::filesystem::remove(base.string() + ".err");
  return r;
}

// Starts `silofill ARGS...` without waiting (stdout/stderr to /dev/null), in CWD if one is given.
inline pid_t start_silofill(const std::vector<std::string>& args, const std::filesystem::path& cwd = {}) {
  std::vector<char*> argv{const_cast<char*>(SILOFILL_BINARY)};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, SILOFILL_BINARY, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

inline int wait_for_exit(pid_t pid, bool* signalled = nullptr) {
  int status = 0;
  waitpid(pid, &status, 0);
  if (signalled) *signalled = WIFSIGNALED(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Waits (at most 60 s) until the file exists.
inline bool file_appears(const std::filesystem::path& file) {
  for (int i = 0; i < 6000; ++i) {
    if (std::filesystem::exists(file)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// Starts the command, waits for `marker` (a file it writes) and stops it with `signal`; its exit code.
inline int start_and_stop(const std::vector<std::string>& args, const std::filesystem::path& marker,
                          int signal = SIGTERM) {
  const pid_t pid = start_silofill(args);
  EXPECT_TRUE(file_appears(marker)) << marker;
  kill(pid, signal);
  return wait_for_exit(pid);
}

}  // namespace silofill::testing
