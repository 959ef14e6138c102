#include "sessions/translation_views.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/error.h"
#include "core/grasp_taxonomy.h"
#include "io/file_util.h"
#include "render/video.h"
#include "sessions/review.h"
#include "sessions/robot_scene.h"
#include "sessions/scene_drawer.h"
#include "sessions/view_legends.h"

namespace pbd {
namespace {

constexpr render::Rgba kRobotColor = kRobotBodyColor;
const render::Rgba kObjectColor = HandObjectSceneOptions{}.object_color;

const Eigen::Isometry3d* PoseAt(const Demonstration& demo, int frame, const std::string& id) {
  for (const ObjectPose& p : demo.frames[static_cast<std::size_t>(frame)].objects) {
    if (p.object_id == id) return &p.X_WO;
  }
  return nullptr;
}

}  // namespace

ExecutionState CalcExecutionState(const RobotPlan& plan, double t) {
  PBD_DEMAND(!plan.points.empty());
  const std::vector<TrajectoryPoint>& p = plan.points;
  ExecutionState s;
  if (t <= p.front().t) {
    s.q_arm = p.front().q_arm;
    s.q_hand = p.front().q_hand;
    return s;
  }
  const auto it = std::upper_bound(p.begin(), p.end(), t, [](double v, const TrajectoryPoint& q) { return v < q.t; });
  const std::size_t k = static_cast<std::size_t>(it - p.begin()) - 1;  // p[k].t <= t
  s.point = static_cast<int>(k);
  if (k + 1 >= p.size()) {
    s.q_arm = p.back().q_arm;
    s.q_hand = p.back().q_hand;
    return s;
  }
  const double u = (t - p[k].t) / (p[k + 1].t - p[k].t);
  s.q_arm = p[k].q_arm + u * (p[k + 1].q_arm - p[k].q_arm);
  s.q_hand = p[k].q_hand + u * (p[k + 1].q_hand - p[k].q_hand);
  return s;
}

namespace {

// The arm and hand drawn once (tessellated) and re-posed for every state of an execution.
struct RobotSceneModels {
  RobotSceneModel arm, hand;
  explicit RobotSceneModels(const RobotSystem& robot)
      : arm(robot.arm(), kRobotColor), hand(robot.hand(), kRobotColor) {}
};

render::Scene MakeExecutionSceneWith(const RobotSceneModels& models, const RobotSystem& robot,
                                     const ArmHandSystem& system, const TaskTranslation& translation,
                                     const ExecutionState& state, const Demonstration& demo,
                                     const std::vector<LoadedObject>& objects) {
  const std::vector<TrajectoryPoint>& points = translation.plan.points;
  PBD_DEMAND(state.point >= 0 && state.point < static_cast<int>(points.size()));
  // The frame the plan last followed, and whether a subtask holds its object now.
  int frame = 0;
  int holding = 0;
  for (int k = 0; k <= state.point; ++k) {
    const TrajectoryPoint& p = points[static_cast<std::size_t>(k)];
    if (p.frame >= 0) frame = p.frame;
    if (p.phase == "grasp") holding = p.subtask;
    if (p.phase == "ungrasp" || p.phase == "depart" || p.phase == "pregrasp") holding = 0;
  }
  frame = std::clamp(frame, 0, static_cast<int>(demo.frames.size()) - 1);
  const Eigen::Isometry3d X_WB = CalcHandBasePose(system, state.q_arm);
  render::Scene scene;
  for (const LoadedObject& o : objects) {
    if (o.mesh.triangles.empty()) continue;
    const Eigen::Isometry3d* X_WO = PoseAt(demo, frame, o.id);
    std::optional<Eigen::Isometry3d> carried;
    for (const SubtaskTranslation& st : translation.subtasks) {
      if (st.subtask != holding || st.object_id != o.id || st.grasp.q.size() == 0) continue;
      // The grasp in the object's frame, from the recognition frame it was mapped at.
      const Eigen::Isometry3d* X_WO_grasp = PoseAt(demo, std::clamp(st.grasp_frame, 0, static_cast<int>(demo.frames.size()) - 1), o.id);
      if (X_WO_grasp != nullptr) carried = X_WB * st.grasp.X_WB.inverse() * *X_WO_grasp;
    }
    if (carried) {
      scene.meshes.push_back(MakeSceneMesh(o.mesh, o.id, *carried, kObjectColor));
    } else if (X_WO != nullptr) {
      scene.meshes.push_back(MakeSceneMesh(o.mesh, o.id, *X_WO, kObjectColor));
    }
  }
  models.arm.AddToScene(robot.arm().CalcLinkPoses(state.q_arm, system.X_WA), &scene);
  models.hand.AddToScene(robot.hand().CalcLinkPoses(state.q_hand, X_WB), &scene);
  return scene;
}

}  // namespace

render::Scene MakeExecutionScene(const RobotSystem& robot, const ArmHandSystem& system,
                                 const TaskTranslation& translation, const ExecutionState& state,
                                 const Demonstration& demo, const std::vector<LoadedObject>& objects) {
  return MakeExecutionSceneWith(RobotSceneModels(robot), robot, system, translation, state, demo, objects);
}

ExecutionMedia WriteExecutionMedia(const RobotSystem& robot, const TaskTranslation& translation,
                                   const PipelineInputs& inputs, const SessionResults& results,
                                   const std::filesystem::path& out_dir, render::RendererKind renderer, bool video,
                                   double fps) {
  ExecutionMedia out;
  const RobotPlan& plan = translation.plan;
  if (!plan.feasible || plan.points.empty()) return out;
  if (!(fps > 0) || !std::isfinite(fps)) throw InputError("execution video: fps: expected a number > 0, got " + FormatNumber(fps));
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir.string() + ": cannot create the folder: " + ec.message());
  const Demonstration demo = MakeDemonstrationWithObjectMotion(inputs.demo, results);
  const ArmHandSystem system = robot.MakeArmHandSystem(translation.X_WA, translation.mount_index);
  SceneDrawer drawer(renderer, 1);
  const RobotSceneModels models(robot);
  auto scene_at = [&](double t) {
    return MakeExecutionSceneWith(models, robot, system, translation, CalcExecutionState(plan, t), demo, inputs.objects);
  };
  // The snapshot instants: per subtask its first grasp point, the middle of its manipulation and
  // its first ungrasp point.
  for (const SubtaskTranslation& st : translation.subtasks) {
    std::vector<double> manipulation;
    double grasp = -1, release = -1;
    for (const TrajectoryPoint& p : plan.points) {
      if (p.subtask != st.subtask) continue;
      if (p.phase == "grasp" && grasp < 0) grasp = p.t;
      if (p.phase == "manipulation" || p.phase == "skill") manipulation.push_back(p.t);
      if (p.phase == "ungrasp" && release < 0) release = p.t;
    }
    if (grasp >= 0) out.snapshot_times.push_back(grasp);
    if (!manipulation.empty()) out.snapshot_times.push_back(manipulation[manipulation.size() / 2]);
    if (release >= 0) out.snapshot_times.push_back(release);
  }
  // One camera for everything: framing the robot at the plan's start, its snapshots and its end.
  render::Scene all;
  std::vector<double> framing = out.snapshot_times;
  framing.push_back(plan.points.front().t);
  framing.push_back(plan.points.back().t);
  for (double t : framing) {
    const render::Scene s = scene_at(t);
    all.meshes.insert(all.meshes.end(), s.meshes.begin(), s.meshes.end());
    all.capsules.insert(all.capsules.end(), s.capsules.begin(), s.capsules.end());
  }
  // The snapshots look closer: at the hand and the objects over the snapshots (the forearm shows).
  render::Scene work;
  for (double t : out.snapshot_times) {
    const ExecutionState state = CalcExecutionState(plan, t);
    for (const render::SceneMesh& m : scene_at(t).meshes) {
      for (const LoadedObject& o : inputs.objects) {
        if (m.name == o.id) work.meshes.push_back(m);
      }
    }
    models.hand.AddToScene(robot.hand().CalcLinkPoses(state.q_hand, CalcHandBasePose(system, state.q_arm)), &work);
  }
  const render::Camera camera = FrameOn(work.meshes.empty() ? all : work, render::CameraPreset::kIso, 4.0 / 3.0, 1.6);
  render::Image grid, row;
  for (std::size_t i = 0; i < out.snapshot_times.size(); ++i) {
    const render::Scene s = scene_at(out.snapshot_times[i]);
    row = JoinSideBySide(row, drawer.DrawAnnotated(s, camera, 320, 240, MakeExecutionLegend(plan, out.snapshot_times[i])));
    if (row.width >= 3 * 320 || i + 1 == out.snapshot_times.size()) {
      grid = JoinAbove(grid, row);
      row = render::Image();
    }
  }
  if (!grid.empty()) {
    out.snapshots = out_dir / "execution.png";
    render::SaveImagePng(grid, out.snapshots);
  }
  if (video) {
    const render::Camera wide = FrameOn(all, render::CameraPreset::kIso, 640.0 / 360.0, 1.02);
    out.video = out_dir / "execution.webm";
    auto writer = render::VideoWriter::Make(out.video, fps, 640, 360);
    const int count = static_cast<int>(std::floor(plan.points.back().t * fps)) + 1;
    for (int i = 0; i < count; ++i) {
      const render::Scene s = scene_at(i / fps);
      writer->Write(drawer.Draw(s, wide, 640, 360));
    }
    out.video_frames = writer->Close();
  }
  return out;
}

render::Scene MakeRobotGraspScene(const RobotSystem& robot, const MappedGrasp& grasp, const LoadedObject& object,
                                  const Eigen::Isometry3d& X_WO) {
  render::Scene scene;
  if (grasp.q.size() != robot.hand().num_positions()) return scene;
  if (!object.mesh.triangles.empty()) scene.meshes.push_back(MakeSceneMesh(object.mesh, object.id, X_WO, kObjectColor));
  const RobotSceneModel hand(robot.hand(), kRobotColor);
  hand.AddToScene(robot.hand().CalcLinkPoses(grasp.q, grasp.X_WB), &scene);
  for (const RobotContact& c : grasp.contacts) {
    scene.points.push_back({c.p_WC, 0.003, kRobotContactColor});
    render::SceneLine l;
    l.p_WA = c.p_WC;
    l.p_WB = c.p_WC + 0.02 * c.n_W;
    l.color = kRobotContactColor;
    scene.lines.push_back(l);
  }
  return scene;
}

render::Scene MakeRobotTaskScene(const RobotSystem& robot, const ArmHandSystem& system, const Eigen::VectorXd& q_arm,
                                 const Eigen::VectorXd& q_hand, const Demonstration& demo, int frame,
                                 const std::vector<LoadedObject>& objects) {
  render::Scene scene;
  for (const LoadedObject& o : objects) {
    const Eigen::Isometry3d* X_WO = PoseAt(demo, frame, o.id);
    if (X_WO == nullptr || o.mesh.triangles.empty()) continue;
    scene.meshes.push_back(MakeSceneMesh(o.mesh, o.id, *X_WO, kObjectColor));
  }
  const RobotSceneModel arm(robot.arm(), kRobotColor);
  arm.AddToScene(robot.arm().CalcLinkPoses(q_arm, system.X_WA), &scene);
  const RobotSceneModel hand(robot.hand(), kRobotColor);
  hand.AddToScene(robot.hand().CalcLinkPoses(q_hand, CalcHandBasePose(system, q_arm)), &scene);
  return scene;
}

TranslationImages WriteTranslationImages(const RobotSystem& robot, const TaskTranslation& translation,
                                         const PipelineInputs& inputs, const SessionResults& results,
                                         const std::filesystem::path& out_dir, render::RendererKind renderer) {
  TranslationImages out;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir.string() + ": cannot create the folder: " + ec.message());
  const Demonstration demo = MakeDemonstrationWithObjectMotion(inputs.demo, results);
  SceneDrawer drawer(renderer, 1);
  const ArmHandSystem system = robot.MakeArmHandSystem(translation.X_WA, translation.mount_index);
  for (std::size_t i = 0; i < translation.subtasks.size() && i < results.subtasks.size(); ++i) {
    const SubtaskTranslation& st = translation.subtasks[i];
    const SubtaskResult& sub = results.subtasks[i];
    const std::string tag = "subtask_" + std::to_string(st.subtask);
    const LoadedObject* object = nullptr;
    for (const LoadedObject& o : inputs.objects) {
      if (o.id == st.object_id) object = &o;
    }
    if (object == nullptr || !sub.grasp || st.grasp.q.size() == 0) continue;
    const int frame = st.grasp_frame;
    const Eigen::Isometry3d* X_WO = PoseAt(demo, frame, object->id);
    if (X_WO == nullptr) continue;
    // One camera for both halves: framing the robot's grasp and the human's together.
    render::Scene human = MakeHandObjectScene(demo, frame, {*object});
    render::Scene robot_scene = MakeRobotGraspScene(robot, st.grasp, *object, *X_WO);
    render::Scene both = human;
    both.meshes.insert(both.meshes.end(), robot_scene.meshes.begin(), robot_scene.meshes.end());
    both.capsules.insert(both.capsules.end(), robot_scene.capsules.begin(), robot_scene.capsules.end());
    const render::Camera camera = FrameOn(both, render::CameraPreset::kIso, 480.0 / 400.0, 1.02);
    const render::Image img = JoinSideBySide(
        drawer.DrawAnnotated(human, camera, 480, 400, MakeHumanGraspLegend(sub, frame, object->id)),
        drawer.DrawAnnotated(robot_scene, camera, 480, 400, MakeRobotGraspLegend(robot.hand_name(), st, object->id)));
    const std::filesystem::path file = out_dir / (tag + "_grasp.png");
    render::SaveImagePng(img, file);
    out.files.push_back(file);
  }
  if (translation.plan.feasible) {
    int last_subtask = 0;
    for (const TrajectoryPoint& p : translation.plan.points) {
      if (p.phase != "grasp" || p.subtask == last_subtask) continue;
      last_subtask = p.subtask;
      const int frame = p.frame >= 0 ? p.frame : 0;
      const render::Scene scene = MakeRobotTaskScene(robot, system, p.q_arm, p.q_hand, demo, frame, inputs.objects);
      const std::filesystem::path file = out_dir / ("subtask_" + std::to_string(p.subtask) + "_robot.png");
      render::ViewLegend legend;
      legend.corner = render::LegendCorner::kAuto;
      legend.title = robot.arm_name() + " + " + robot.hand_name() + " at subtask " + std::to_string(p.subtask) + "'s grasp";
      legend.entries.push_back({"robot arm and hand", kRobotColor, render::LegendMarker::kSwatch});
      legend.entries.push_back({"objects at frame " + std::to_string(frame), kObjectColor, render::LegendMarker::kSwatch});
      render::SaveImagePng(drawer.DrawAnnotated(scene, FrameOn(scene, render::CameraPreset::kIso, 640.0 / 480.0, 1.05), 640, 480,
                                                legend),
                           file);
      out.files.push_back(file);
    }
  }
  out.renderer_note = drawer.fallback_reason();
  return out;
}

}  // namespace pbd
