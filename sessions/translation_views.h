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

/// The plan's state at time t (s, clamped to the plan): joint positions interpolated linearly
/// between the trajectory points around t; `point` the index of the point at or before t.
/// PBD_DEMAND: a plan with points.
struct ExecutionState {
  Eigen::VectorXd q_arm, q_hand;
  int point = 0;
};
ExecutionState CalcExecutionState(const RobotPlan& plan, double t);

/// The arm and hand at `state` of `translation`'s plan among the objects (Kang §8.7, Fig. 90): the
/// object a subtask holds — from its "grasp" point to its "ungrasp" point — carried by the robot
/// hand at the mapped grasp's offset, every other object where the recording has it at the frame
/// the plan last followed (the first frame before any).
render::Scene MakeExecutionScene(const RobotSystem& robot, const ArmHandSystem& system,
                                 const TaskTranslation& translation, const ExecutionState& state,
                                 const Demonstration& demo, const std::vector<LoadedObject>& objects);

struct ExecutionMedia {
  std::filesystem::path snapshots;  ///< execution.png
  std::vector<double> snapshot_times;  ///< s on the plan's clock, left to right
  std::filesystem::path video;      ///< execution.webm, when written
  int video_frames = 0;
};

/// For a feasible plan, into `out_dir`: `execution.png`, snapshots of the robot's execution from
/// one fixed camera framing the hand and the objects over them (Fig. 90) — per subtask at its grasp, mid-manipulation and release, three to a
/// row, 320 × 240 each — and, with `video`, `execution.webm`, the whole plan in real time at `fps`.
/// An infeasible plan writes nothing (empty result).
ExecutionMedia WriteExecutionMedia(const RobotSystem& robot, const TaskTranslation& translation,
                                   const PipelineInputs& inputs, const SessionResults& results,
                                   const std::filesystem::path& out_dir, render::RendererKind renderer, bool video,
                                   double fps);

}  // namespace pbd
