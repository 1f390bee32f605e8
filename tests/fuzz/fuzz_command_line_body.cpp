// silofill::fuzz::command_line (fuzz_bodies.hpp): app::run_cli on argv built from the fuzzer's bytes.
#include <unistd.h>

#include <array>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_bodies.hpp"
#include "silofill/app/cli.hpp"
#include "silofill/study/processes.hpp"

namespace silofill::fuzz {
namespace {

// std::cout and std::cerr into strings for the life of the object.
class Captured {
 public:
  Captured() : out_(std::cout.rdbuf(out_text_.rdbuf())), err_(std::cerr.rdbuf(err_text_.rdbuf())) {}
  ~Captured() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }
  Captured(const Captured&) = delete;
  Captured& operator=(const Captured&) = delete;
  std::string err() const { return err_text_.str(); }

 private:
  std::ostringstream out_text_, err_text_;
  std::streambuf* out_;
  std::streambuf* err_;
};

std::vector<std::string> lines_of(std::string_view text) {
  std::vector<std::string> lines;
  while (!text.empty()) {
    const std::size_t eol = text.find('\n');
    lines.emplace_back(text.substr(0, eol));
    if (eol == std::string_view::npos) break;
    text.remove_prefix(eol + 1);
  }
  return lines;
}

}  // namespace

std::string command_line(std::string_view data) {
  // One process (processes.hpp). Naming processes() here also makes the linker take the serial processes
  // before the commands that need them (the static libraries depend on each other).
  if (data.empty() || !study::processes().root()) return {};
  constexpr std::array<const char*, 3> kCommands{"check", "rt", "theory"};
  const std::string command = kCommands[static_cast<unsigned char>(data[0]) % kCommands.size()];
  data.remove_prefix(1);
  const std::size_t nul = data.find('\0');
  std::vector<std::string> args = lines_of(data.substr(0, nul));
  for (const std::string& a : args)
    if (a.find('/') != std::string::npos || a.rfind("--out", 0) == 0 ||
        a.find("--replace") != std::string::npos)
      return {};  // the target fuzzes what silofill reads, not where it may write

  static int counter = 0;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("silofill-fuzz-cli-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::filesystem::path scene = dir / "scene.toml";
  if (nul != std::string_view::npos) std::ofstream(scene, std::ios::binary) << data.substr(nul + 1);
  for (std::string& a : args)
    if (a == "@scene") a = scene.string();
  args.insert(args.begin(), command);
  args.insert(args.begin(), "silofill");
  if (command == "theory") args.insert(args.end(), {"--no-plot", "--out", (dir / "out").string()});

  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::string broken;
  try {
    int code = 0;
    std::string err;
    {
      const Captured captured;
      code = app::run_cli(static_cast<int>(argv.size()), argv.data());
      err = captured.err();
    }
    if (code != 0 && code != 2) broken = "exit code " + std::to_string(code) + " (expected 0 or 2)";
    if (code == 2 && err.empty()) broken = "exit code 2 without a message";
  } catch (const std::exception& e) {
    broken = std::string("an exception escaped run_cli: ") + e.what();
  } catch (...) {
    broken = "a non-standard exception escaped run_cli";
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return broken;
}

}  // namespace silofill::fuzz
