#include "saved_run.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "member_table.hpp"
#include "reanalysis_record.hpp"
#include "silofill/scene/lattice_checks.hpp"
#include "silofill/study/lattice_checkpoint.hpp"

namespace silofill::study {
namespace {

namespace fs = std::filesystem;

// The scene of the record, with the members and seed the run ended with; nothing, with a message, when it
// does not load or is not the scene the run had (its binding differs).
std::optional<scene::Scene> rebuilt_scene(const fs::path& dir, const ReanalysisRecord& r, std::ostream& err) {
  const scene::LoadResult loaded = scene::load_scene_text(r.scene_text, r.source, r.overrides);
  for (const scene::Diagnostic& d : loaded.problems)
    fmt::print(err, "silofill compare: {}: scene.text: {}\n", (dir / kReanalysisFile).string(), d.format());
  if (!loaded.scene) return std::nullopt;
  scene::Scene s = *loaded.scene;
  s.lattice.members = r.members;
  s.lattice.seed = r.seed;
  if (const std::string b = checkpoint_binding(s); b != r.binding) {
    fmt::print(err,
               "silofill compare: {}: the scene rebuilt from it has binding '{}' (expected the run's '{}'; "
               "was the file edited, or written by another silofill version?)\n",
               (dir / kReanalysisFile).string(), b, r.binding);
    return std::nullopt;
  }
  return s;
}

}  // namespace

std::optional<SavedRun> load_saved_run(const fs::path& dir, std::ostream& err) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    fmt::print(err, "silofill compare: {}: no such directory (expected the --out of a `silofill run`)\n",
               dir.string());
    return std::nullopt;
  }
  SavedRun run;
  ReanalysisRecord record;
  try {
    record = read_reanalysis_record(dir);
  } catch (const ReanalysisRecordError& e) {
    fmt::print(err, "silofill compare: {}\n", e.what());
    return std::nullopt;
  }
  run.bootstrap = record.bootstrap;
  std::optional<scene::Scene> s = rebuilt_scene(dir, record, err);
  if (!s) return std::nullopt;
  run.scene = std::move(*s);
  const std::optional<lattice::LatticeParams> params = scene::lattice_params_of(run.scene, err);
  if (!params) return std::nullopt;
  run.params = *params;
  try {
    run.ensemble = lattice::combine_members(
        run.params, read_member_tables(dir, run.params.members, run.params.columns, run.params.two_species));
  } catch (const MemberTableError& e) {
    fmt::print(err, "silofill compare: {}\n", e.what());
    return std::nullopt;
  }
  return run;
}

}  // namespace silofill::study
