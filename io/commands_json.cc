#include "io/commands_json.h"

#include <nlohmann/json.hpp>

namespace pbd {
namespace {

using nlohmann::ordered_json;

ordered_json Pose(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d p = X.translation();
  return {{"position", {p.x(), p.y(), p.z()}}, {"quaternion", {q.w(), q.x(), q.y(), q.z()}}};
}

}  // namespace

std::string WriteCommandsJson(const CommandsFile& file) {
  ordered_json j;
  j["format"] = "pbd-commands";
  j["version"] = 1;
  j["pbd_version"] = file.pbd_version;
  j["session"] = {{"file", file.session}, {"revision", file.session_revision}, {"results_digest", file.results_digest}};
  j["recording"] = {{"name", file.recording_name}, {"content_hash", file.recording_hash}};
  j["accepted"] = {{"by", file.accepted_by}, {"at", file.accepted_at}};
  j["robot"] = nullptr;
  ordered_json cmds = ordered_json::array();
  for (const TaskCommand& c : file.commands) {
    ordered_json o;
    o["op"] = c.op;
    o["frame"] = c.frame;
    o["t"] = c.t;
    if (c.X_WH) o["hand_pose"] = Pose(*c.X_WH);
    if (!c.object.empty()) o["object"] = c.object;
    if (c.X_WO) o["object_pose"] = Pose(*c.X_WO);
    if (!c.via_X_WO.empty()) {
      ordered_json via = ordered_json::array();
      for (const Eigen::Isometry3d& X : c.via_X_WO) via.push_back(Pose(X));
      o["via"] = via;
    }
    if (!c.grasp_type.empty()) {
      o["grasp"] = {{"type", c.grasp_type}, {"name", c.grasp_name}, {"virtual_fingers", c.virtual_fingers}};
    }
    cmds.push_back(o);
  }
  j["commands"] = cmds;
  return j.dump(2) + "\n";
}

}  // namespace pbd
