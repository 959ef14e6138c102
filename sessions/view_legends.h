#pragma once
// The legends drawn over the report's 3-D views (docs/rendering.md "Legends and labels"): what each
// colour of a view means, in the view itself, so an image read outside the report still explains
// itself. Plain render::ViewLegend values; SceneDrawer::DrawAnnotated draws them.

#include <string>
#include <vector>

#include "core/robot_plan.h"
#include "core/session.h"
#include "core/task_translation.h"
#include "render/panels.h"
#include "render/scene.h"

namespace pbd {

/// The colours the views share (display RGB, opaque).
inline constexpr render::Rgba kWebEdgeColor{0.12f, 0.14f, 0.18f, 1.0f};
inline constexpr render::Rgba kWebNormalColor{0.10f, 0.55f, 0.60f, 1.0f};
inline constexpr render::Rgba kHandBoneColor{0.78f, 0.55f, 0.42f, 1.0f};
inline constexpr render::Rgba kWebObjectColor{0.80f, 0.84f, 0.90f, 1.0f};
inline constexpr render::Rgba kPathColor{0.85f, 0.35f, 0.10f, 1.0f};
inline constexpr render::Rgba kStationaryColor{0.82f, 0.83f, 0.85f, 1.0f};
inline constexpr render::Rgba kMotionLightColor{0.78f, 0.86f, 0.96f, 1.0f};
inline constexpr render::Rgba kMotionDeepColor{0.12f, 0.32f, 0.66f, 1.0f};
inline constexpr render::Rgba kRobotBodyColor{0.55f, 0.58f, 0.64f, 1.0f};
inline constexpr render::Rgba kRobotContactColor{0.85f, 0.10f, 0.10f, 1.0f};

/// "thumb", "index, middle" — the real fingers of a virtual finger, as the printout names them.
std::string FormatVirtualFingerMembers(const VirtualFinger& vf);

/// The grasp view: "Frame f · <label>", the hand model and the object.
render::ViewLegend MakeGraspViewLegend(const SubtaskResult& subtask, int frame, bool textured_object);

/// The contact web view: "Contact web · frame f · {(1)(2345)}", one dot per virtual finger with its
/// fingers (VF1 red, VF2 blue, VF3 green, as AddContactWeb colours them), the palm's effective
/// contact point when the palm touches, the web edges, the object normals, the hand's bone axes and
/// the object.
render::ViewLegend MakeContactWebLegend(const GraspRecognition& grasp, const std::string& object_id);

/// The object-motion view: "<object> · frames g → u", the poses light to deep blue, the path, and
/// every stationary object of `scene` (the meshes not named "<object>@<frame>").
render::ViewLegend MakeObjectMotionLegend(const SubtaskResult& subtask, const std::vector<int>& frames,
                                          const render::Scene& scene);

/// A key frame of a subtask (a 320 × 240 tile): "Frame f · <what>".
render::ViewLegend MakeKeyFrameLegend(int frame, const std::string& what, double t);

/// The human half of a grasp pair (Kang Figs. 76, 78, 88, 89): "Human · <label>", the hand model
/// at `frame` and the object.
render::ViewLegend MakeHumanGraspLegend(const SubtaskResult& subtask, int frame, const std::string& object_id);

/// The robot half: "<hand> · power|precision grasp", the robot hand, its contacts with normals and
/// the object with the grasp's ε when it is feasible.
render::ViewLegend MakeRobotGraspLegend(const std::string& hand, const SubtaskTranslation& st, const std::string& object_id);

/// A tile of the execution snapshots (Fig. 90): "Subtask k · <phase> · t = 3.20 s" at time `t` of
/// the plan (PBD_DEMAND: a plan with points).
render::ViewLegend MakeExecutionLegend(const RobotPlan& plan, double t);

}  // namespace pbd
