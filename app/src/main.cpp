// silofill: the command-line entry point. Any failure becomes a message and a non-zero exit code.
#include <exception>
#include <iostream>

#include "silofill/app/cli.hpp"
#include "silofill/app/commands.hpp"
#include "silofill/study/processes.hpp"

int main(int argc, char** argv) {
  try {
    const silofill::study::ProcessSession session(argc, argv);
    return silofill::app::run_cli(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "silofill: error: " << e.what() << "\n";
    return silofill::app::kExitFailure;
  } catch (...) {
    std::cerr << "silofill: error: unknown exception\n";
    return silofill::app::kExitFailure;
  }
}
