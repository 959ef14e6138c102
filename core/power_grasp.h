#pragma once
// Kang §7.7 power ("enveloping") grasp generation, reactive-planning style: (1) approach alignment
// of the hand's pivot frame with the human approach vector, rotated in steps with repulsion on
// collision (§7.7.2); (2) the approach phase, pure translation by the object's attraction on the
// pivot point; (3) the adjustment phase, rotation about the pivot by the normalised sum of the palm
// contacts' quaternions plus the object's pull; (4) the wrapping phase, each finger flexed proximal
// to distal until each link touches (§7.7.3). Fingers are fully extended (a gripper's jaws fully
// open) during (1)–(3). Collision per §7.6 (core/robot_collision). Every choice the thesis leaves
// open is in docs/translator.md "Power grasp (§7.7)". Units: m, rad; W the world frame.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/collision.h"
#include "core/grasp_quality.h"
#include "core/robot_collision.h"
#include "core/robot_grasp.h"
#include "core/surface_sampling.h"
#include "core/units.h"

namespace pbd {

/// The object to grasp: its mesh model (frame O), its §7.6 oriented surface points (in O, 1–3 mm
/// apart: CalcOrientedSurfacePoints) and its pose. Both pointers must outlive the call.
struct PowerGraspObject {
  const CollisionObject* collision = nullptr;
  const std::vector<OrientedPoint>* points = nullptr;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  /// The height (W z, m) of the surface the object stands on, when known: in the wrapping phase a
  /// finger link also stops where it touches that plane (the thesis's scenes have no table; ours
  /// do). Contacts and quality remain those with the object.
  std::optional<double> support_z;
};

/// The human cue (Kang §7.5, §7.7.2): the hand poses at the grasp frame g and k = 2 frames before,
/// and the fixed placement of the robot hand's base relative to the human hand.
struct PowerGraspCue {
  Eigen::Isometry3d X_WH_grasp = Eigen::Isometry3d::Identity();   ///< T_g
  Eigen::Isometry3d X_WH_before = Eigen::Isometry3d::Identity();  ///< T_{g−k}
  Eigen::Isometry3d X_HB = Eigen::Isometry3d::Identity();         ///< robot base B in the human hand H
};

struct PowerGraspParams {
  double step = 0.002;                   ///< δ (m): approach, repulsion and adjustment step
  double rotation_step = DegToRad(5.0);  ///< approach alignment step; cap of each θ_j (rad)
  double touch_gap = 0.0005;             ///< a link this close (m) touches (approach, wrapping)
  double target_gap = 0.00025;           ///< where conservative advances aim (m, < touch_gap)
  double contact_tolerance = 0.002;      ///< links within this gap (m) are reported as contacts
  double max_approach_distance = 0.3;    ///< travel (m) after which the palm "never reached" it
  int max_repulsion_steps = 60;          ///< per alignment step
  int max_adjustment_steps = 40;
  double adjustment_converged_angle = DegToRad(0.05);  ///< |Q̂| rotation below this: aligned (rad)
  double wrap_max_angle_step = DegToRad(5.0);          ///< revolute joints, per wrapping iteration (rad)
  double wrap_max_slide_step = 0.005;                  ///< prismatic joints, per wrapping iteration (m)
  int max_wrap_steps_per_joint = 120;
  /// Two contacts oppose when their normals are more than this apart (rad).
  double opposing_angle = DegToRad(90.0);
  double penetration_tolerance = 1e-5;  ///< deeper than this (m) is interpenetration
  /// Ferrari–Canny ε etc. (core/grasp_quality); the grasp needs force closure to be feasible.
  GraspQualityParams quality;
};

/// Kang §7.7: the power grasp of `object` by the hand of `collision_model` (its RobotModel must
/// declare a hand) under the functional mapping `mapping` (fingers playing no VF stay extended).
/// Returns a MappedGrasp of kind kPower: X_WB, q (within the joint limits), the contacts, all with
/// gap ≤ contact_tolerance and none within 2 mm of another (palm: up to four spread points;
/// fingers: each touching link's nearest point, or the two ends of a link lying along a flat face,
/// or a box link's corners on it), max_penetration, quality, iterations (planner steps).
/// feasible = false with a one-line reason when no collision-free approach alignment exists, the
/// palm never reaches the object, an extended finger meets it before the palm and the hand cannot
/// slide past (unless two such fingers oppose: the object is then cradled by the open fingers and
/// wrapping follows), fewer than two opposing contacts result, or there is no force closure.
/// Deterministic. Throws InputError "power grasp: <what>: expected ..., got ..." for missing
/// object data, non-positive or non-finite params, or negative iteration caps.
MappedGrasp CalcPowerGrasp(const RobotCollisionModel& collision_model, const FunctionalMapping& mapping,
                           const PowerGraspObject& object, const PowerGraspCue& cue,
                           const PowerGraspParams& params = {});

/// The extended posture used during the approach (Kang §7.7.3): from the reference posture (every
/// joint at 0 clamped into its limits), each finger joint whose fingertip velocity lies mostly along
/// the pivot frame's y is a spread joint and stays at the reference; every other finger joint flexes,
/// closing where its fingertip moves along +z of the pivot frame and towards the opposing fingers
/// (+x for primary fingers, −x for secondary ones), and starts at its other ("open") limit.
/// `closing` (optional) receives, per entry of q, +1 / −1 for the closing direction of a flexing
/// joint and 0 for the others (spread joints, joints of no finger).
Eigen::VectorXd CalcExtendedPosture(const RobotModel& model, std::vector<int>* closing = nullptr);

}  // namespace pbd
