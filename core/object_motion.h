#pragma once
// Object motion during a manipulation phase (Kang §6.3.2, eq. 5, Figs. 48–50): with k the grasp
// frame and l the ungrasp frame, ΔT_{k,k+j} = T_hand^{k+j} (T_hand^k)^-1, and the object's pose at
// frame k+j is ΔT_{k,k+j} X_WO^k. T_hand is either the palm X_WH (default) or the fingertip
// polygon frame X_WA, the transform of hand and fingers together. The hand-and-finger motion
// ΔA = X_WA^{k+j} (X_WA^k)^-1 splits into the proximal motion (arm and wrist, the palm's motion)
// ΔP = X_WH^{k+j} (X_WH^k)^-1 and the distal motion (fingers, "precision handling") ΔD = ΔA ΔP^-1,
// all in W. The palm is the default reference because the breakpoints sit mid-rest, while the
// fingers still close or open around the object (docs/task-analysis.md).
#include <string>
#include <vector>
#include <Eigen/Geometry>
#include "core/demonstration.h"
#include "core/motion_profiles.h"

namespace pbd {

enum class HandReference { kFingertipPolygon, kPalm };

struct ManipulationMotion {
  int subtask = 1;
  std::string object_id;
  int grasp_frame = 0, ungrasp_frame = 0;
  /// One entry per frame grasp..ungrasp inclusive (index j ↔ frame grasp + j).
  std::vector<Eigen::Isometry3d> X_WO;      // object pose
  std::vector<Eigen::Isometry3d> total;     // ΔT_{k,k+j} of the chosen reference (moves the object)
  std::vector<Eigen::Isometry3d> proximal;  // ΔP_{k,k+j}
  std::vector<Eigen::Isometry3d> distal;    // ΔD_{k,k+j} = ΔA ΔP^-1 (identity when profiles are absent)
  std::vector<std::string> warnings;
};

/// Kang §6.3.2 for one manipulation phase. `X_WH` per frame (e.g. the demo's frames, possibly
/// adjusted), `profiles` the fingertip polygon frames X_WA (required for kFingertipPolygon; with
/// kPalm and empty X_WA the distal motion is identity). Throws InputError when grasp ≥ ungrasp or either is
/// outside the frames ("subtask 2: grasp 14, ungrasp 14: expected grasp < ungrasp"), or X_WO_grasp
/// is not rigid. Warns when the manipulation phase has one frame or none strictly inside.
ManipulationMotion CalcManipulationMotion(const std::vector<Eigen::Isometry3d>& X_WH, const MotionProfiles& profiles,
                                          int subtask, int grasp_frame, int ungrasp_frame,
                                          const std::string& object_id, const Eigen::Isometry3d& X_WO_grasp,
                                          HandReference reference = HandReference::kPalm);

/// X_WH of every frame of `demo`.
std::vector<Eigen::Isometry3d> CollectHandPoses(const Demonstration& demo);

/// Pose of `object_id` at `frame`: the frame's tracked pose when it has one, else the object's
/// X_WO_before. Throws InputError "object 'peg_1': no pose at frame 12 (not tracked, no
/// X_WO_before)" or "object 'x': not in the demonstration".
Eigen::Isometry3d FindObjectPose(const Demonstration& demo, const std::string& object_id, int frame);

/// Every object's pose at every frame (Kang Fig. 50): each object stays where it was until a
/// manipulation moves it, follows the motion through that phase and rests at its last pose after.
/// `motions` in increasing frame order. Result [object index of demo.objects][frame]. Throws
/// InputError when a motion names an unknown object or lies outside the frames.
std::vector<std::vector<Eigen::Isometry3d>> CalcObjectTrajectories(const Demonstration& demo,
                                                                   const std::vector<ManipulationMotion>& motions);

}  // namespace pbd
