#pragma once
// What the task translator (Kang §7, Fig. 74; sessions/translation.h) concluded for one robot — the
// mapped grasp of every subtask and the plan of the whole task — and which robot the operator asked
// for. Plain data: a session keeps both (core/session.h, docs/sessions.md "Robots"), so a review
// shows the plan that an acceptance binds, and a re-run maps again only the subtasks whose inputs
// changed.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/robot_grasp.h"
#include "core/robot_plan.h"

namespace pbd {

/// A robot the session's task is mapped onto (`pbd analyze --robot`): robot files (docs/robots.md)
/// or bundled names, as the operator gave them.
struct RobotTarget {
  std::string arm = "puma560";
  std::string hand;
  /// The arm's base position in W (m), its axes those of W; absent: placed automatically.
  std::optional<Eigen::Vector3d> arm_base;
  /// "wrist", "back" or "thumb-side"; empty: the first that serves (docs/translator.md).
  std::string mount;
};

struct SubtaskTranslation {
  int subtask = 0;
  /// Digest of what this subtask's mapping read (the robot, the subtask's inputs, the label in
  /// force, the object's pose at the recognition frame, the table): a re-run reuses the stored
  /// mapping while it is unchanged. Empty outside a session.
  std::string input_digest;
  std::string object_id;
  std::string grasp_label;   ///< GraspTypeId of the label in force
  MappedGrasp grasp;         ///< at the recognition frame, in W
  int grasp_frame = 0;       ///< the recognition frame the grasp was mapped at
  double mapping_ms = 0;     ///< not stored (timing)
};

struct TaskTranslation {
  std::string arm_name;
  std::string hand_name;
  /// Digest of the robot: its target and the bytes of its robot and description files. Empty
  /// outside a session.
  std::string robot_digest;
  /// Digest of everything the plan read (the robot, the human results' inputs, every mapping): a
  /// re-run reuses the stored plan while it is unchanged. Empty outside a session.
  std::string plan_digest;
  Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
  bool arm_placed_automatically = false;
  std::string mount;          ///< the mount planned with
  int mount_index = 0;        ///< into RobotSystem::mounts()
  std::vector<SubtaskTranslation> subtasks;
  RobotPlan plan;
  double planning_ms = 0;     ///< not stored (timing)
  std::vector<std::string> warnings;  ///< one line each (e.g. a subtask without a recognised grasp)
};

}  // namespace pbd
