#pragma once
// The commands file that `pbd emit` writes (docs/sessions.md "Commands", schema
// docs/schemas/commands.schema.json): the accepted task as a sequence of task-level robot commands
// — approach, grasp, move, release per subtask, then depart (the phases of Kang §4.2 in robot
// terms). Units: m; poses {"position": [x, y, z], "quaternion": [w, x, y, z]} in the world frame W.
// The robot-specific joint trajectories of the translator (Kang §7) extend each command with a
// "robot" block when a robot is mapped; until then "robot" is null.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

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
};

/// Deterministic JSON (2-space indent, trailing newline).
std::string WriteCommandsJson(const CommandsFile& file);

}  // namespace pbd
