#include "core/robot_commands.h"

#include "core/error.h"

namespace pbd {

RobotCommands MakeRobotCommands(const std::string& arm_model, const std::string& hand_model, const RobotPlan& plan,
                                const std::vector<MappedGrasp>& grasps, const PlanApproval& approval) {
  if (!approval.accepted) {
    throw InputError("robot commands: plan approval: expected an accepted plan, got one that is not accepted");
  }
  if (approval.by.empty() || approval.at.empty() || approval.results_digest.empty()) {
    throw InputError("robot commands: plan approval: expected who accepted it, when and on which results, got '" +
                     approval.by + "', '" + approval.at + "', '" + approval.results_digest + "'");
  }
  if (!plan.feasible) throw InputError("robot commands: plan: expected a feasible plan, got: " + plan.reason);
  if (plan.points.empty()) throw InputError("robot commands: plan: expected a trajectory, got none");
  if (grasps.size() != plan.subtasks.size()) {
    throw InputError("robot commands: grasps: expected " + std::to_string(plan.subtasks.size()) + " (one per subtask), got " +
                     std::to_string(grasps.size()));
  }
  RobotCommands out;
  out.arm_model = arm_model;
  out.hand_model = hand_model;
  out.approval = approval;
  out.plan = plan;
  out.grasps = grasps;
  return out;
}

}  // namespace pbd
