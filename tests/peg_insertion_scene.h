#pragma once
// The Chapter 8 peg insertion as the tracking tests use it (Kang §6.5.2): a synthesized insert
// subtask with noisy, drifting tracker data, the table and receptacle as stationary objects, the
// tracker's manipulation motion, and a ray-casting scene with the peg at its grasp pose. Shared by
// tests/core/object_tracking_test.cc (simulated range images) and tests/vision/
// stereo_tracking_test.cc (stereo-recovered ones).
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "core/hand_model.h"
#include "core/motion_profiles.h"
#include "core/object_motion.h"
#include "core/object_tracking.h"
#include "core/primitive_shapes.h"
#include "core/ray_casting.h"
#include "core/task_synthesizer.h"

namespace pbd::testing {

struct PegInsertionScene {
  SynthesizedTask task;
  SubtaskTruth subtask;
  TriangleMesh peg;
  std::vector<StationaryObject> stationary;  ///< the table, then the receptacle
  ManipulationMotion motion;                 ///< the tracker's, from the grasp to the ungrasp frame
  RayCastScene scene;                        ///< table, receptacle, peg (at the grasp pose)
  int peg_id = -1;
  /// The peg's true pose at every frame from the grasp to the ungrasp frame.
  std::vector<Eigen::Isometry3d> truth;
};

inline Eigen::Isometry3d TranslationPose(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

inline PegInsertionScene MakePegInsertionScene(std::uint32_t seed) {
  PegInsertionScene s;
  TaskSynthesisParams p;
  SubtaskSpec spec;
  spec.kind = ManipulationKind::kInsert;
  spec.manipulation_s = 2.4;
  p.subtasks = {spec};
  p.position_noise = 0.002;
  p.orientation_noise = 0.01;
  p.drift_rate = 0.004;
  p.seed = seed;
  s.task = MakeTaskDemonstration(p);
  s.subtask = s.task.truth.subtasks[0];
  s.peg = MakePeg();
  const TriangleMesh rec = MakeReceptacle(), table = MakeBox(1.5, 1.5, 0.02);
  const Eigen::Isometry3d X_WR = *s.task.demo.objects[1].X_WO_before;
  s.stationary = {{"table", table, TranslationPose(0.4, 0, -0.02)}, {"receptacle_1", rec, X_WR}};
  const MotionProfiles prof = CalcMotionProfiles(s.task.demo, HandModel::Make(s.task.demo.hand));
  const Eigen::Isometry3d X_WO_grasp = s.task.demo.frames[static_cast<size_t>(s.subtask.grasp_frame)].objects[0].X_WO;
  s.motion = CalcManipulationMotion(CollectHandPoses(s.task.demo), prof, 1, s.subtask.grasp_frame, s.subtask.ungrasp_frame,
                                    "peg_1", X_WO_grasp);
  s.scene.AddObject(table, s.stationary[0].X_WO, "table");
  s.scene.AddObject(rec, X_WR, "receptacle");
  s.peg_id = s.scene.AddObject(s.peg, X_WO_grasp, "peg");
  for (int f = s.subtask.grasp_frame; f <= s.subtask.ungrasp_frame; ++f) {
    s.truth.push_back(s.task.demo.frames[static_cast<size_t>(f)].objects[0].X_WO);
  }
  return s;
}

/// The larger displacement of the peg's tip and top centre between two poses (its spin about its
/// own axis does not count).
inline double PegError(const Eigen::Isometry3d& X, const Eigen::Isometry3d& truth) {
  return std::max((X * Eigen::Vector3d(0, 0, 0) - truth * Eigen::Vector3d(0, 0, 0)).norm(),
                  (X * Eigen::Vector3d(0, 0, 0.09) - truth * Eigen::Vector3d(0, 0, 0.09)).norm());
}

}  // namespace pbd::testing
