// The robot's execution video (issue 5: "a 10 s execution video at 30 fps rendered in under 30 s";
// Kang §8.7, Fig. 90): the bundled pick-and-place planned onto the PUMA 560 with the Utah/MIT hand
// (9.1 s of motion), its execution.webm at 30 fps, 640 × 360, EGL — the snapshots and framing
// included. Wall time (llvmpipe renders on its own threads). Results in docs/performance.md.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "render/renderer.h"
#include "sessions/translation.h"
#include "sessions/translation_views.h"
#include "sessions/workflow.h"

namespace pbd {
namespace {

void BM_ExecutionVideo30Fps(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pbd_execution_video_bench";
  std::filesystem::create_directories(dir);
  const std::filesystem::path copy = dir / "pick_and_place_cylinder.json";
  std::filesystem::copy_file(std::filesystem::path(PBD_SOURCE_DIR) / "assets/recordings/pick_and_place_cylinder.json", copy,
                             std::filesystem::copy_options::overwrite_existing);
  AnalyzeOptions options;
  options.overwrite = true;
  AnalyzeRecording(copy, dir / "pick.session.json", options);
  const StoredSession stored = LoadSession(dir / "pick.session.json");
  const PipelineInputs inputs = LoadSessionInputs(stored);
  const std::unique_ptr<RobotSystem> robot = RobotSystem::Load({});
  const TaskTranslation t = TranslateTask(*robot, inputs, stored.session.results);
  if (!t.plan.feasible) {
    state.SkipWithError(("the plan is infeasible: " + t.plan.reason).c_str());
    return;
  }
  int frames = 0;
  for (auto _ : state) {
    const ExecutionMedia media =
        WriteExecutionMedia(*robot, t, inputs, stored.session.results, dir / "robot", render::RendererKind::kEgl, true, 30.0);
    frames = media.video_frames;
  }
  state.counters["video_frames"] = frames;
  state.counters["motion_s"] = t.plan.duration;
}
BENCHMARK(BM_ExecutionVideo30Fps)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace pbd
