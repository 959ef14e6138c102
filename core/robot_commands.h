#pragma once
// The robot commands of an accepted plan (Kang §7.9: joint trajectories fed to the arm and hand,
// plus skill-library calls): the one gate between a plan and anything a robot could execute. Made
// only by MakeRobotCommands, which refuses an unaccepted or infeasible plan; io/robot_commands_io
// writes it as JSON and CSV.

#include <string>
#include <vector>

#include "core/robot_grasp.h"
#include "core/robot_plan.h"

namespace pbd {

/// Who accepted the plan, when, and on which results (from the session's acceptance).
struct PlanApproval {
  bool accepted = false;
  std::string by;
  std::string at;              ///< ISO 8601 UTC
  std::string results_digest;  ///< the results the acceptance was given on
};

struct RobotCommands {
  std::string arm_model;
  std::string hand_model;
  PlanApproval approval;
  RobotPlan plan;                   ///< feasible, with its trajectory and skill calls
  std::vector<MappedGrasp> grasps;  ///< per subtask, in order
};

/// The commands of `plan`. Throws InputError "robot commands: ..." when the approval is not an
/// acceptance (naming who/what is missing), the plan is infeasible (with its reason) or has no
/// trajectory, or the grasps do not match its subtasks.
RobotCommands MakeRobotCommands(const std::string& arm_model, const std::string& hand_model, const RobotPlan& plan,
                                const std::vector<MappedGrasp>& grasps, const PlanApproval& approval);

}  // namespace pbd
