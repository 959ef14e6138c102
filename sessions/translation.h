#pragma once
// The task translator run on a session (Kang §7, Fig. 74; docs/translator.md "From a session"):
// for each subtask the human grasp in force is mapped onto the robot hand — the local functional
// mapping of its virtual fingers (§7.4), then the power grasp (§7.7) for a volar label or the
// fingertip precision grasp (§7.8) otherwise, with its quality measures — and the arm's motion for
// the whole task is planned around those grasps (§7.5), screw-turning hints becoming skill calls.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/power_grasp.h"
#include "core/precision_grasp.h"
#include "core/robot_collision.h"
#include "core/robot_model.h"
#include "core/robot_plan.h"
#include "core/session.h"
#include "core/task_translation.h"
#include "sessions/pipeline.h"

namespace pbd {

/// Which robot: robot files (docs/robots.md) or bundled names ("puma560", "utah_mit_hand",
/// "salisbury_hand", "parallel_jaw_gripper": assets/robots/<name>.robot.json).
struct RobotSystemOptions {
  std::string arm = "puma560";
  std::string hand = "utah_mit_hand";
  /// The arm's base in W; absent: placed automatically where every grasp, approach and release
  /// pose of the task is reachable (docs/translator.md "Arm placement").
  std::optional<Eigen::Isometry3d> X_WA;
  /// How the hand sits on the flange (docs/translator.md "Mounting the hand"): "wrist" (the arm
  /// behind the wrist, along the pivot's −x, like a forearm), "back" (behind the palm, along −z),
  /// "thumb-side" (beside the primary finger, along −y); empty: the first of those three from which
  /// the task can be planned.
  std::string mount;
  /// Clearance (m) between the hand's extent on the mounting side and the flange.
  double mount_standoff = 0.03;
};

/// The loaded arm and hand with what planning needs of them. Not copyable (the system points into it).
class RobotSystem {
 public:
  /// Loads both robot files (a name without '/' or '.json' is a bundled model). Throws InputError
  /// naming the file; when the arm has no arm declaration or the hand no hand declaration.
  static std::unique_ptr<RobotSystem> Load(const RobotSystemOptions& options);

  RobotSystem(const RobotSystem&) = delete;
  RobotSystem& operator=(const RobotSystem&) = delete;

  const RobotModel& arm() const { return *arm_; }
  const RobotModel& hand() const { return *hand_; }
  const RobotCollisionModel& hand_collision() const { return *hand_collision_; }
  const RobotCollisionModel& arm_collision() const { return *arm_collision_; }
  const std::string& arm_name() const { return arm_name_; }
  const std::string& hand_name() const { return hand_name_; }
  /// The mounts to try, in order (one when RobotSystemOptions::mount names it): name and X_FB, the
  /// hand's base in the flange frame.
  const std::vector<std::pair<std::string, Eigen::Isometry3d>>& mounts() const { return mounts_; }
  /// True when the arm is the PUMA 560 and its closed-form IK reproduces the model's kinematics.
  bool closed_form_ik() const { return closed_form_ik_; }
  /// The arm system at base X_WA with mount `mount` (index into mounts()), with its IK (closed
  /// form or damped least squares).
  ArmHandSystem MakeArmHandSystem(const Eigen::Isometry3d& X_WA, int mount) const;
  const RobotSystemOptions& options() const { return options_; }

 private:
  RobotSystem() = default;
  RobotSystemOptions options_;
  std::unique_ptr<RobotModel> arm_, hand_;
  std::unique_ptr<RobotCollisionModel> hand_collision_, arm_collision_;
  std::string arm_name_, hand_name_;
  std::vector<std::pair<std::string, Eigen::Isometry3d>> mounts_;
  bool closed_form_ik_ = false;
};

struct TranslationParams {
  PowerGraspParams power;
  PrecisionGraspParams precision;
  PlanParams plan;
  double surface_spacing = 0.003;  ///< m; Kang §7.6: object points 1–3 mm apart
};

/// What a session re-run may reuse (docs/sessions.md "Re-running only what a change affects").
struct TranslationReuse {
  std::string robot_digest;                   ///< CalcRobotDigest of the robot
  std::string human_digest;                   ///< the human results' digest (RunPipeline's)
  const TaskTranslation* previous = nullptr;  ///< the stored results of the same robot, or null
};

/// Which subtasks a run mapped again and which mappings it took from the stored results.
struct TranslationRunReport {
  std::vector<int> remapped;
  std::vector<int> reused;
  bool replanned = true;  ///< false: the stored plan was kept (nothing it read changed)
};

/// Maps every subtask's grasp and plans the task. A subtask without a grasped object or a
/// recognised grasp makes the plan infeasible with that reason (nothing is silently skipped).
/// Throws InputError for results that do not fit the inputs.
/// With `reuse`, the result carries its digests (SubtaskTranslation::input_digest,
/// TaskTranslation::robot_digest and plan_digest) and a stored mapping (plan) whose digest is
/// unchanged is taken as it is instead of being computed again.
TaskTranslation TranslateTask(const RobotSystem& robot, const PipelineInputs& inputs, const SessionResults& results,
                              const TranslationParams& params = {}, const TranslationReuse* reuse = nullptr,
                              TranslationRunReport* report = nullptr);

/// Checks that a stored translation fits the robot (position counts of every grasp and trajectory
/// state, the mount index), so drawing it cannot index out of range. Throws InputError
/// "<source>: ..." naming what does not fit.
void CheckTranslationFits(const RobotSystem& robot, const TaskTranslation& translation, const std::string& source);

/// The robot files a session's target names: a bundled name (no '/' and no ".json") in the assets;
/// any other path relative to the session's folder and inside it, or "asset:<path>" (the rule of
/// the recording's path; docs/sessions.md "Paths"). Throws InputError naming the field
/// ("robots[0].hand") for a path outside both places.
RobotSystemOptions ResolveRobotTarget(const RobotTarget& target, const std::filesystem::path& session_dir,
                                      const std::string& source, const std::string& field);

/// The digest of a robot: the target as the session states it and the bytes of the arm's and the
/// hand's robot and description files (not their meshes). Throws InputError for a missing file.
std::string CalcRobotDigest(const RobotTarget& target, const RobotSystemOptions& resolved);

/// Kang §7.5: the robot hand's base relative to the human hand frame H when the robot's pivot frame
/// sits on the human palm's pivot — §7.7.1's "point on the surface of the palm between the
/// fingers": the volar palm plane's point at the MCP row, midway between the index and little
/// MCPs (the palm's effective point p_HP moved distally to the MCP row), z out of the palm, x from
/// the thumb across to the fingers: the fixed relative pose the pregrasp starts from.
Eigen::Isometry3d CalcHumanToRobotHand(const HandModel& human, const RobotModel& hand);

}  // namespace pbd
