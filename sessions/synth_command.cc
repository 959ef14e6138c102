#include "sessions/synth_command.h"

#include "core/task_synthesizer.h"
#include "io/ground_truth_json.h"
#include "io/recording_json.h"

namespace pbd {

std::vector<std::filesystem::path> RunSynth(const SynthOptions& options, const std::filesystem::path& out_recording) {
  RandomTaskOptions o;
  o.subtasks = options.subtasks;
  o.kinds.clear();
  for (const std::string& k : options.kinds) o.kinds.push_back(ParseManipulationKind(k));
  if (o.kinds.empty()) o.kinds = {ManipulationKind::kPickAndPlace, ManipulationKind::kInsert, ManipulationKind::kScrew};
  o.rate = options.rate;
  o.noise_scale = options.noise_scale;
  o.pause_probability = options.pause_probability;
  o.drop_probability = options.drop_probability;
  o.drift_rate = options.drift_rate;
  o.duration_scale = options.duration_scale;
  o.track_objects = options.track_objects;
  o.seed = options.seed;
  TaskSynthesisParams params = options.scenario.empty() ? MakeRandomTaskParams(o) : MakeScenarioParams(options.scenario);
  if (options.scenario.empty() || !options.name.empty()) {
    params.name = options.name.empty() ? out_recording.stem().string() : options.name;
  }
  const SynthesizedTask task = MakeTaskDemonstration(params);
  std::filesystem::path truth_path = out_recording;
  truth_path.replace_extension(".truth.json");
  SaveRecordingJson(task.demo, out_recording);
  SaveGroundTruthJson(task.truth, task.demo.name, truth_path);
  return {out_recording, truth_path};
}

}  // namespace pbd
