#include "sessions/synth_command.h"

#include <algorithm>
#include <cstdio>
#include <optional>

#include "core/error.h"
#include "core/primitive_shapes.h"
#include "core/range_simulation.h"
#include "core/ray_casting.h"
#include "core/task_synthesizer.h"
#include "io/ground_truth_json.h"
#include "io/range_image_io.h"
#include "io/recording_json.h"
#include "sessions/scene_builder.h"

namespace pbd {

void AddSimulatedRangeImages(const std::string& mode, const std::filesystem::path& out_recording, SynthesizedTask* task) {
  const bool v1 = mode == "version1";
  if (!v1 && mode != "version2") throw InputError("range images: expected version1 or version2, got '" + mode + "'");
  Demonstration& demo = task->demo;
  const int n = static_cast<int>(demo.frames.size());
  if (v1 && task->truth.subtasks.size() != 1) {
    throw InputError("range images: version1 is the analysis of a 1-task (Kang §6.3.1), got " +
                     std::to_string(task->truth.subtasks.size()) + " subtasks");
  }
  const std::vector<LoadedObject> objects = LoadSceneObjects(demo, out_recording.parent_path());
  // The objects' true poses at a frame: tracked (synthesized exactly), else before the task — after
  // it at the last frame of a Version 1 recording.
  auto pose_at = [&](std::size_t i, int f) -> std::optional<Eigen::Isometry3d> {
    for (const ObjectPose& p : demo.frames[static_cast<std::size_t>(f)].objects) {
      if (p.object_id == demo.objects[i].id) return p.X_WO;
    }
    if (f == n - 1 && demo.objects[i].X_WO_after) return demo.objects[i].X_WO_after;
    return demo.objects[i].X_WO_before;
  };
  RayCastScene scene;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  int placed = 0;
  std::vector<int> ids(objects.size(), -1);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::optional<Eigen::Isometry3d> X = pose_at(i, 0);
    if (objects[i].mesh.triangles.empty() || !X) continue;
    ids[i] = scene.AddObject(objects[i].mesh, *X, objects[i].id);
    centre += X->translation();
    ++placed;
  }
  if (placed > 0) centre /= placed;
  centre.z() = 0;
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.translation() = Eigen::Vector3d(centre.x(), centre.y(), -0.02);
  scene.AddObject(MakeBox(1.5, 1.5, 0.02), X_WT, "table");
  // Version 1: the light-stripe rangefinder's 256 × 240 (§3.1); Version 2: the stereo rig's
  // reference camera at 320 × 240 (§3.2); both looking at the workspace from the front left, above.
  RangeCamera camera;
  camera.width = v1 ? 256 : 320;
  camera.height = 240;
  const double f = 1.1 * camera.width;
  camera.intrinsics = {f, f, (camera.width - 1) / 2.0, (camera.height - 1) / 2.0};
  camera.X_WC = MakeLookAtPose(centre + Eigen::Vector3d(-0.45, -0.35, 0.65), centre + Eigen::Vector3d(0, 0, 0.03));
  const std::string folder = out_recording.stem().string() + "_range";
  const std::filesystem::path dir = out_recording.parent_path() / folder;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create the folder: " + ec.message());
  for (int fr = 0; fr < n; ++fr) {
    if (v1 && fr != 0 && fr != n - 1) continue;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (ids[i] < 0) continue;
      if (const std::optional<Eigen::Isometry3d> X = pose_at(i, fr)) scene.SetPose(ids[i], *X);
    }
    const RangeSensorModel model = v1 ? MakeLightStripeModel(static_cast<std::uint32_t>(fr + 1))
                                      : MakeMultibaselineStereoModel(static_cast<std::uint32_t>(fr + 1));
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%04d.json", fr);
    SaveRangeImage(SimulateRangeImage(scene, camera, model), dir / name);
    demo.frames[static_cast<std::size_t>(fr)].range_image = folder + "/" + name;
  }
  // What the range data are to recover.
  for (const SubtaskTruth& st : task->truth.subtasks) {
    for (DemoObject& o : demo.objects) {
      if (o.id != st.object_id) continue;
      if (v1) o.X_WO_after.reset();
    }
    if (v1) continue;
    for (int fr = st.grasp_frame + 1; fr < st.ungrasp_frame && fr < n; ++fr) {
      std::vector<ObjectPose>& poses = demo.frames[static_cast<std::size_t>(fr)].objects;
      poses.erase(std::remove_if(poses.begin(), poses.end(), [&](const ObjectPose& p) { return p.object_id == st.object_id; }),
                  poses.end());
    }
  }
}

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
  if (options.range_images == "version1") params.track_objects = false;
  if (options.range_images == "version2") params.track_objects = true;
  SynthesizedTask task = MakeTaskDemonstration(params);
  if (!options.range_images.empty()) AddSimulatedRangeImages(options.range_images, out_recording, &task);
  std::filesystem::path truth_path = out_recording;
  truth_path.replace_extension(".truth.json");
  SaveRecordingJson(task.demo, out_recording);
  SaveGroundTruthJson(task.truth, task.demo.name, truth_path);
  return {out_recording, truth_path};
}

}  // namespace pbd
