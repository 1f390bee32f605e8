// libFuzzer entry point for silofill::fuzz::command_line (fuzz_bodies.hpp); built by the clang preset "fuzz".
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_bodies.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string broken =
      silofill::fuzz::command_line(std::string_view(reinterpret_cast<const char*>(data), size));
  if (!broken.empty()) {
    std::fprintf(stderr, "fuzz_command_line: broken promise: %s\n", broken.c_str());
    std::abort();
  }
  return 0;
}
