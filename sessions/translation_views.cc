#include "sessions/translation_views.h"

#include "core/error.h"
#include "io/file_util.h"
#include "sessions/review.h"
#include "sessions/robot_scene.h"
#include "sessions/scene_drawer.h"

namespace pbd {
namespace {

const render::Rgba kRobotColor{0.55f, 0.58f, 0.64f, 1.0f};
const render::Rgba kObjectColor{0.58f, 0.70f, 0.86f, 1.0f};

const Eigen::Isometry3d* PoseAt(const Demonstration& demo, int frame, const std::string& id) {
  for (const ObjectPose& p : demo.frames[static_cast<std::size_t>(frame)].objects) {
    if (p.object_id == id) return &p.X_WO;
  }
  return nullptr;
}

}  // namespace

render::Scene MakeRobotGraspScene(const RobotSystem& robot, const MappedGrasp& grasp, const LoadedObject& object,
                                  const Eigen::Isometry3d& X_WO) {
  render::Scene scene;
  if (grasp.q.size() != robot.hand().num_positions()) return scene;
  if (!object.mesh.triangles.empty()) scene.meshes.push_back(MakeSceneMesh(object.mesh, object.id, X_WO, kObjectColor));
  const RobotSceneModel hand(robot.hand(), kRobotColor);
  hand.AddToScene(robot.hand().CalcLinkPoses(grasp.q, grasp.X_WB), &scene);
  for (const RobotContact& c : grasp.contacts) {
    scene.points.push_back({c.p_WC, 0.003, {0.85f, 0.1f, 0.1f, 1.0f}});
    render::SceneLine l;
    l.p_WA = c.p_WC;
    l.p_WB = c.p_WC + 0.02 * c.n_W;
    l.color = {0.85f, 0.1f, 0.1f, 1.0f};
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
    const render::Image img = JoinSideBySide(drawer.Draw(human, camera, 480, 400), drawer.Draw(robot_scene, camera, 480, 400));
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
      render::SaveImagePng(drawer.Draw(scene, FrameOn(scene, render::CameraPreset::kIso, 640.0 / 480.0, 1.05), 640, 480), file);
      out.files.push_back(file);
    }
  }
  out.renderer_note = drawer.fallback_reason();
  return out;
}

}  // namespace pbd
