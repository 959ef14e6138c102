#include "sessions/example_recordings.h"

#include <system_error>

#include "core/demo_synthesizer.h"
#include "core/error.h"
#include "core/task_synthesizer.h"
#include "io/recording_json.h"

namespace pbd {

std::vector<std::filesystem::path> GenerateExampleRecordings(const std::filesystem::path& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw InputError("cannot create " + out_dir.string() + ": " + ec.message());
  std::vector<std::filesystem::path> written;
  // A 1-task pick-and-place of the 3.3 cm cylinder at a modern glove/tracker rate (120 Hz).
  const PickAndPlaceParams params;
  const auto path = out_dir / (params.name + ".json");
  SaveRecordingJson(MakePickAndPlaceDemonstration(params), path);
  std::filesystem::remove(path.string() + ".bak", ec);
  written.push_back(path);
  // The bundled scenarios (`pbd synth <name>.json --scenario <name>` writes the same bytes).
  for (const std::string& name : ScenarioNames()) {
    const auto rec = out_dir / (name + ".json");
    SaveRecordingJson(MakeTaskDemonstration(MakeScenarioParams(name)).demo, rec);
    std::filesystem::remove(rec.string() + ".bak", ec);
    written.push_back(rec);
  }
  return written;
}

}  // namespace pbd
