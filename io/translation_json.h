#pragma once
// The translator's results as the session file keeps them (docs/sessions.md "Robots", schema
// docs/schemas/session.schema.json `$defs/robot_result`): the robot asked for, and per robot the
// mapped grasp of every subtask and the plan with its whole trajectory. Read strictly, like the
// rest of the session (an unknown key, a missing field, a value of the wrong kind is an InputError
// naming the file and the field's path).
//
// Exact: a translation written and read back is bit-identical (numbers are written with every
// digit; a pose is {"position": [x, y, z], "rotation": [3 rows of 3]} — the rotation matrix itself,
// not a quaternion, so reading gives the very matrix that was written). A re-run that reuses a
// stored mapping therefore plans from exactly the grasp a fresh run computes.
//
// io internal (nlohmann is private to pbd_io): used by io/session_json.cc.

#include <string>

#include <nlohmann/json.hpp>

#include "core/task_translation.h"

namespace pbd {

nlohmann::ordered_json WriteRobotTargetJson(const RobotTarget& target);
/// Throws InputError for a bad target (an empty hand, a mount other than "", "wrist", "back",
/// "thumb-side", a non-finite base).
RobotTarget ReadRobotTargetJson(const nlohmann::json& value, const std::string& source, const std::string& path);

/// A plan's trajectory (per state: t, subtask, phase, frame or null, arm and hand positions and
/// velocities) and its skill calls, as the session and the commands file write them.
nlohmann::ordered_json WriteTrajectoryJson(const RobotPlan& plan);
nlohmann::ordered_json WriteSkillCallsJson(const RobotPlan& plan);

/// Every stored field (not the timings mapping_ms and planning_ms).
nlohmann::ordered_json WriteTaskTranslationJson(const TaskTranslation& translation);
TaskTranslation ReadTaskTranslationJson(const nlohmann::json& value, const std::string& source, const std::string& path);

}  // namespace pbd
