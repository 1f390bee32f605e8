// `silofill scenes`: the shipped scenes and sweeps, by the names `silofill run NAME` and `silofill sweep
// NAME` take, with their descriptions.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>

#include "shipped_data.hpp"
#include "silofill/app/commands.hpp"
#include "silofill/scene/shipped.hpp"

namespace silofill::app {
namespace {

void print_table(std::ostream& out, const std::vector<scene::ShippedFile>& files) {
  std::size_t width = 0;
  for (const auto& f : files) width = std::max(width, f.name.size());
  for (const auto& f : files) {
    const std::string text = f.problem.empty() ? f.description : "(cannot be read: " + f.problem + ")";
    fmt::print(out, "  {:<{}}  {}\n", f.name, width, text);
  }
}

}  // namespace

int scenes_command(std::ostream& out, std::ostream& err) {
  const DataDirectory& data = data_directory();
  if (!data.dir) {
    std::string looked;
    for (const auto& p : data.looked_in) looked += (looked.empty() ? "" : ", ") + p.string();
    fmt::print(err, "silofill scenes: no shipped data beside the program (looked in {})\n",
               looked.empty() ? "nothing: the program's own path is unknown" : looked);
    return kExitFailure;
  }
  const auto scenes_dir = *data.dir / "scenes";
  const auto sweeps_dir = *data.dir / "sweeps";
  fmt::print(out, "Scenes in {} (silofill run NAME):\n", scenes_dir.string());
  print_table(out, scene::shipped_files(scenes_dir, "scene"));
  fmt::print(out, "\nSweeps in {} (silofill sweep NAME --out DIR):\n", sweeps_dir.string());
  print_table(out, scene::shipped_files(sweeps_dir, "sweep"));
  return kExitOk;
}

}  // namespace silofill::app
