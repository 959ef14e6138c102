#pragma once
// The commands file that `pbd emit` writes (docs/sessions.md "Commands", schema
// docs/schemas/commands.schema.json): the accepted task as a sequence of task-level robot commands
// — approach, grasp, move, release per subtask, then depart (the phases of Kang §4.2 in robot
// terms). Units: m; poses {"position": [x, y, z], "quaternion": [w, x, y, z]} in the world frame W.
// The translator's robot-specific plan (Kang §7: the mapped grasps, the arm and hand joint
// trajectories and the skill calls) goes into the "robot" block when a robot is mapped; else it is
// null. The same trajectory as CSV: WriteRobotTrajectoryCsv.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/robot_commands.h"

namespace pbd {

struct TaskCommand {
  std::string op;                              ///< "approach", "grasp", "move", "release", "depart"
  int frame = 0;                               ///< the recording frame it was taken from
  double t = 0;                                ///< s
  std::optional<Eigen::Isometry3d> X_WH;       ///< hand (palm) pose to reach
  std::string object;                          ///< the object acted on (empty: none)
  std::optional<Eigen::Isometry3d> X_WO;       ///< object pose to reach (move)
  std::vector<Eigen::Isometry3d> via_X_WO;     ///< object poses on the way (move), in order
  std::string grasp_type;                      ///< GraspTypeId (grasp)
  std::string grasp_name;                      ///< GraspLabelName (grasp)
  std::string virtual_fingers;                 ///< e.g. "{(1)(2345)}" (grasp)
};

struct CommandsFile {
  std::string pbd_version;
  std::string session;          ///< the session file's name
  int session_revision = 0;
  std::string results_digest;
  std::string recording_name;
  std::string recording_hash;
  std::string accepted_by;
  std::string accepted_at;
  std::vector<TaskCommand> commands;
  std::optional<RobotCommands> robot;  ///< made through MakeRobotCommands (the acceptance gate)
};

/// Deterministic JSON (2-space indent, trailing newline).
std::string WriteCommandsJson(const CommandsFile& file);

/// A plan for review before acceptance (`pbd plan`): {"format": "pbd-robot-plan", "version": 1,
/// "robot": the same block as the commands file's, with "accepted": null}; infeasible plans too
/// (their reason, the grasps that were mapped, no trajectory).
std::string WriteRobotPlanJson(const std::string& arm, const std::string& hand, const RobotPlan& plan,
                               const std::vector<MappedGrasp>& grasps);

/// What a plan.json says in brief (for the batch index).
struct RobotPlanSummary {
  std::string arm;
  std::string hand;
  bool feasible = false;
  std::string reason;
  double duration_s = 0;
  int states = 0;
};

/// Reads a `pbd-robot-plan` file written by WriteRobotPlanJson. Throws InputError naming the file
/// for an unreadable file, invalid JSON, another format or a missing field.
RobotPlanSummary ReadRobotPlanSummary(const std::filesystem::path& path);

/// The robot trajectory of accepted commands as CSV: a header `t,subtask,phase,frame,<arm joints>,<hand joints>,` then
/// `qd_<joint>` for every joint; one row per trajectory point; SI units (rad or m, per second for
/// the velocities); numbers with 9 significant digits. Skill calls are in the JSON only (their
/// rows have phase "skill").
std::string WriteRobotTrajectoryCsv(const RobotCommands& commands);

}  // namespace pbd
