#include "sessions/view_legends.h"

#include <cmath>
#include <cstdio>

#include "core/contact_web.h"
#include "core/grasp_taxonomy.h"
#include "sessions/contact_web_scene.h"
#include "sessions/scene_builder.h"
#include "sessions/translation_views.h"
#include "core/error.h"

namespace pbd {
namespace {

const char* kDot = "\xC2\xB7";     // ·
const char* kArrow = "\xE2\x86\x92";  // →

}  // namespace

std::string FormatVirtualFingerMembers(const VirtualFinger& vf) {
  std::string out;
  for (int f : vf.fingers) out.append(out.empty() ? "" : ", ").append(ContactFingerName(f));
  return out;
}

render::ViewLegend MakeGraspViewLegend(const SubtaskResult& subtask, int frame, bool textured_object) {
  render::ViewLegend legend;
  legend.corner = render::LegendCorner::kAuto;
  legend.title = std::string("Frame ").append(std::to_string(frame)).append(" ").append(kDot).append(" ").append(GraspLabelName(subtask.label));
  const HandObjectSceneOptions colours;
  legend.entries.push_back({"hand model", colours.skin, render::LegendMarker::kSwatch});
  if (!subtask.object.id.empty()) {
    legend.entries.push_back({subtask.object.id + (textured_object ? " (textured scan)" : ""), colours.object_color,
                              render::LegendMarker::kSwatch});
  }
  return legend;
}

render::ViewLegend MakeContactWebLegend(const GraspRecognition& grasp, const std::string& object_id) {
  render::ViewLegend legend;
  legend.corner = render::LegendCorner::kAuto;
  legend.title = std::string("Contact web ").append(kDot).append(" frame ").append(std::to_string(grasp.frame)).append(" ").append(kDot).append(" ").append(grasp.best.notation);
  for (std::size_t k = 0; k < grasp.best.vfs.size(); ++k) {
    legend.entries.push_back({"VF" + std::to_string(k + 1) + ": " + FormatVirtualFingerMembers(grasp.best.vfs[k]),
                              VirtualFingerColor(static_cast<int>(k)), render::LegendMarker::kDot});
  }
  for (const ContactPoint& c : grasp.contacts) {
    if (c.finger != 0) continue;
    legend.entries.push_back({"palm's effective contact point", VirtualFingerColor(FindVirtualFinger(grasp.best, 0)),
                              render::LegendMarker::kLargeDot});
    break;
  }
  legend.entries.push_back({"contact web edges", kWebEdgeColor, render::LegendMarker::kLine});
  legend.entries.push_back({"object normals", kWebNormalColor, render::LegendMarker::kLine});
  legend.entries.push_back({"hand (bone axes)", kHandBoneColor, render::LegendMarker::kLine});
  if (!object_id.empty()) legend.entries.push_back({object_id, kWebObjectColor, render::LegendMarker::kSwatch});
  return legend;
}

render::ViewLegend MakeObjectMotionLegend(const SubtaskResult& subtask, const std::vector<int>& frames,
                                          const render::Scene& scene) {
  render::ViewLegend legend;
  legend.corner = render::LegendCorner::kAuto;
  if (frames.empty()) return legend;
  const std::string first = std::to_string(frames.front()), last = std::to_string(frames.back());
  legend.title = std::string(subtask.object.id).append(" ").append(kDot).append(" frames ").append(first).append(" ").append(kArrow).append(" ").append(last);
  std::string poses = "the ";
  poses.append(subtask.object.id).append(" at ").append(std::to_string(frames.size())).append(" frames, light ").append(kArrow).append(" deep");
  legend.entries.push_back({poses, kMotionLightColor, render::LegendMarker::kGradient, kMotionDeepColor});
  legend.entries.push_back({"path of its centre", kPathColor, render::LegendMarker::kLine});
  const std::string moving = subtask.object.id + "@";
  for (const render::SceneMesh& m : scene.meshes) {
    if (m.name.rfind(moving, 0) == 0) continue;
    legend.entries.push_back({m.name + " (stationary)", kStationaryColor, render::LegendMarker::kSwatch});
  }
  return legend;
}

render::ViewLegend MakeKeyFrameLegend(int frame, const std::string& what, double t) {
  render::ViewLegend legend;
  legend.title = std::string("Frame ").append(std::to_string(frame)).append(" ").append(kDot).append(" ").append(what).append(" ").append(kDot).append(" ").append(FormatFixed(t, 2)).append(" s");
  return legend;
}

// The left half of a grasp pair: the human's grasp at the recognition frame.
render::ViewLegend MakeHumanGraspLegend(const SubtaskResult& sub, int frame, const std::string& object_id) {
  render::ViewLegend legend;
  legend.corner = render::LegendCorner::kAuto;
  legend.title = std::string("Human ").append(kDot).append(" ").append(GraspLabelName(sub.label));
  legend.entries.push_back({"hand model at frame " + std::to_string(frame), HandObjectSceneOptions{}.skin, render::LegendMarker::kSwatch});
  legend.entries.push_back({object_id, HandObjectSceneOptions{}.object_color, render::LegendMarker::kSwatch});
  return legend;
}

// The right half: the robot hand's mapped grasp with its contacts and quality.
render::ViewLegend MakeRobotGraspLegend(const std::string& hand, const SubtaskTranslation& st, const std::string& object_id) {
  render::ViewLegend legend;
  legend.corner = render::LegendCorner::kAuto;
  legend.title = std::string(hand).append(" ").append(kDot).append(" ").append(st.grasp.kind == RobotGraspKind::kPower ? "power" : "precision")
                     .append(" grasp").append(st.grasp.feasible ? "" : " (infeasible)");
  legend.entries.push_back({"robot hand", kRobotBodyColor, render::LegendMarker::kSwatch});
  legend.entries.push_back({std::to_string(st.grasp.contacts.size()) + " contacts with their normals", kRobotContactColor,
                            render::LegendMarker::kDot});
  legend.entries.push_back({object_id + (st.grasp.feasible ? ", \xCE\xB5 = " + FormatFixed(st.grasp.quality.epsilon, 4) : std::string()),
                            HandObjectSceneOptions{}.object_color, render::LegendMarker::kSwatch});
  return legend;
}

// A tile of the execution snapshots: "Subtask k · grasp · t = 3.20 s".
render::ViewLegend MakeExecutionLegend(const RobotPlan& plan, double t) {
  const TrajectoryPoint& p = plan.points[static_cast<std::size_t>(CalcExecutionState(plan, t).point)];
  render::ViewLegend legend;
  legend.title = std::string("Subtask ").append(std::to_string(p.subtask)).append(" ").append(kDot).append(" ").append(p.phase)
                     .append(" ").append(kDot).append(" t = ").append(FormatFixed(t, 2)).append(" s");
  return legend;
}

}  // namespace pbd
