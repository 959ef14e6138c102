// Translator speed (issue 7): the whole plan for the bundled 2-task demonstration (Chapter 8 peg
// insertion) — grasp mapping of both subtasks, arm placement and the trajectory — target < 2 s; and
// the trajectory planner alone on a one-subtask task with an exact-IK arm. Results in
// docs/performance.md "Translator — whole plan".
#include <filesystem>

#include <benchmark/benchmark.h>

#include "sessions/translation.h"
#include "sessions/workflow.h"

namespace pbd {
namespace {

std::filesystem::path MakeSession(const std::string& recording) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pbd_robot_plan_bench";
  std::filesystem::create_directories(dir);
  const std::filesystem::path copy = dir / (recording + ".json");
  std::filesystem::copy_file(std::filesystem::path(PBD_SOURCE_DIR) / "assets/recordings" / (recording + ".json"), copy,
                             std::filesystem::copy_options::overwrite_existing);
  const std::filesystem::path session = dir / (recording + ".session.json");
  AnalyzeOptions options;
  options.overwrite = true;
  AnalyzeRecording(copy, session, options);
  return session;
}

void TranslateBundled(benchmark::State& state, const std::string& recording, const std::string& hand) {
  const std::filesystem::path session = MakeSession(recording);
  RobotSystemOptions o;
  o.hand = hand;
  const std::unique_ptr<RobotSystem> robot = RobotSystem::Load(o);
  const StoredSession stored = LoadSession(session);
  const PipelineInputs inputs = LoadSessionInputs(stored);
  int feasible = 0;
  for (auto _ : state) {
    const TaskTranslation t = TranslateTask(*robot, inputs, stored.session.results);
    feasible = t.plan.feasible ? 1 : 0;
    benchmark::DoNotOptimize(t.plan.points.size());
  }
  state.counters["feasible"] = feasible;
}

void BM_TranslateChapter8UtahMit(benchmark::State& state) { TranslateBundled(state, "chapter8_peg_insertion", "utah_mit_hand"); }
void BM_TranslateChapter8Salisbury(benchmark::State& state) { TranslateBundled(state, "chapter8_peg_insertion", "salisbury_hand"); }
void BM_TranslateChapter8Gripper(benchmark::State& state) { TranslateBundled(state, "chapter8_peg_insertion", "parallel_jaw_gripper"); }
void BM_TranslatePickAndPlaceUtahMit(benchmark::State& state) { TranslateBundled(state, "pick_and_place_cylinder", "utah_mit_hand"); }
BENCHMARK(BM_TranslateChapter8UtahMit)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_TranslateChapter8Salisbury)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_TranslateChapter8Gripper)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_TranslatePickAndPlaceUtahMit)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace pbd
