#pragma once
// Views of the translator's results (docs/rendering.md "Robots"): the robot hand's mapped grasp on
// the object beside the human's (Kang Figs. 76, 78, 88, 89), and the arm and hand at a state of
// the planned motion among the scene's objects.

#include <filesystem>
#include <string>
#include <vector>

#include "core/demonstration.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "sessions/scene_builder.h"
#include "sessions/translation.h"

namespace pbd {

/// The robot hand at its mapped grasp (X_WB, q) with the grasped object at X_WO, the contacts as
/// red points with their normals as short lines. Empty when the grasp has no hand pose (q empty).
render::Scene MakeRobotGraspScene(const RobotSystem& robot, const MappedGrasp& grasp, const LoadedObject& object,
                                  const Eigen::Isometry3d& X_WO);

/// The arm and hand at configuration (q_arm, q_hand) with every object of `demo` at `frame`.
render::Scene MakeRobotTaskScene(const RobotSystem& robot, const ArmHandSystem& system, const Eigen::VectorXd& q_arm,
                                 const Eigen::VectorXd& q_hand, const Demonstration& demo, int frame,
                                 const std::vector<LoadedObject>& objects);

struct TranslationImages {
  std::vector<std::filesystem::path> files;  ///< written, in order
  std::string renderer_note;                 ///< why EGL fell back to Embree, or empty
};

/// Writes into `out_dir`: per subtask with a mapped hand pose `subtask_<k>_grasp.png` (human grasp
/// at the recognition frame | robot grasp, one camera for both), and for a feasible plan
/// `subtask_<k>_robot.png` (the arm and hand at the grasp state among the objects).
TranslationImages WriteTranslationImages(const RobotSystem& robot, const TaskTranslation& translation,
                                         const PipelineInputs& inputs, const SessionResults& results,
                                         const std::filesystem::path& out_dir, render::RendererKind renderer);

}  // namespace pbd
