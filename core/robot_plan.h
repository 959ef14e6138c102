#pragma once
// The robot's motion for a whole demonstrated task (Kang §7.5, Fig. 74; §7.9 and §9.3.3 for the
// screw-turning skill): per subtask the pregrasp path planned backwards from the mapped grasp and
// following the human hand's path, a straight final approach, the hand closing, the manipulation
// following the object's motion, the hand opening and the departure; time-parameterised within the
// joint velocity limits; a repetitive screw-turning motion becomes a `turn_screw` skill call
// instead of a raw replay. Collision checking is injected (the caller poses the arm, hand and
// scene), so this file knows kinematics, not geometry. Frames: W world, A the arm's base, F its
// flange, B the hand's base (root link), O an object. Units: m, rad, s.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/robot_grasp.h"
#include "core/robot_model.h"

namespace pbd {

/// Inverse kinematics of the arm: a configuration placing the flange at X_AF, the one nearest
/// q_near when several exist (the PUMA's closed form, or damped least squares for other arms), or
/// nullopt when the pose is unreachable within the joint limits.
using ArmIkFunction =
    std::function<std::optional<Eigen::VectorXd>(const Eigen::Isometry3d& X_AF, const Eigen::VectorXd& q_near)>;

/// Clearance of a robot state (m): the smallest distance between the arm or hand links and the scene
/// objects at time-index `frame` (the grasped object excluded while `holding`), negative when
/// penetrating. `away_W` (may be null) receives the unit direction in W that moves the hand away
/// from the nearest obstacle (the obstacle's surface normal there; Kang §7.7.2 repulsion), or zero
/// when unknown.
using ClearanceFunction = std::function<double(const Eigen::VectorXd& q_arm, const Eigen::VectorXd& q_hand,
                                               int frame, bool holding, Eigen::Vector3d* away_W)>;

/// The arm with the hand on its flange.
struct ArmHandSystem {
  const RobotModel* arm = nullptr;   ///< with an arm declaration (flange)
  const RobotModel* hand = nullptr;  ///< with a hand declaration
  Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();  ///< the arm's base in W
  Eigen::Isometry3d X_FB = Eigen::Isometry3d::Identity();  ///< the hand's base in the flange frame
  ArmIkFunction ik;
  Eigen::VectorXd q_arm_home;        ///< the arm's start configuration (and IK seed)
};

/// A screw-turning hint for a subtask (Kang §6.7, §9.3.3): the interval, axis and turns.
struct ScrewHint {
  int first_frame = 0;
  int last_frame = 0;
  double turns = 0;                                  ///< signed about axis_W (right hand)
  double frequency_hz = 0;
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();
};

/// What the planner needs for one subtask.
struct SubtaskPlanInput {
  int subtask = 1;        ///< 1-based
  int grasp_frame = 0;    ///< g
  int ungrasp_frame = 0;  ///< u
  std::string object_id;  ///< the grasped object
  MappedGrasp grasp;      ///< in W at the grasp frame (X_WB, q)
  /// The hand's open posture for the approach and release (fingers extended; gripper open).
  Eigen::VectorXd q_hand_open;
  /// X_WO of the grasped object at every frame in [g, u] (index frame − g).
  std::vector<Eigen::Isometry3d> X_WO;
  std::vector<ScrewHint> screw_hints;
};

struct PlanInput {
  std::vector<double> t;                     ///< recording times (s), strictly increasing
  std::vector<Eigen::Isometry3d> X_WH;       ///< the human hand (palm) pose per frame
  std::vector<SubtaskPlanInput> subtasks;    ///< in order, non-overlapping
};

struct PlanParams {
  double approach_distance = 0.05;   ///< m, straight final approach along the pivot's −z before the grasp
  double approach_duration = 1.0;    ///< s, nominal, before velocity scaling
  double close_duration = 0.6;       ///< s, open → grasp posture
  double open_duration = 0.6;        ///< s, grasp → open posture
  double depart_distance = 0.05;     ///< m, straight retreat after the release
  double depart_duration = 0.8;      ///< s
  /// Kang §7.5: checking resolution between trajectory points: no link point moves more than
  /// `check_step` and no joint more than `check_angle` between two checked states.
  double check_step = 0.01;          ///< m
  double check_angle = 0.017453292519943295;  ///< rad (1°)
  double min_clearance = 0.0;        ///< m; a checked state below it is a collision
  /// A human-path waypoint that collides is repulsed — moved along the obstacle's normal there
  /// (the clearance's away direction; the approach direction reversed when it gives none) — by up
  /// to this distance in check_step steps; a waypoint still colliding is dropped.
  double max_repulsion = 0.10;       ///< m
  double velocity_scale = 1.0;       ///< fraction of the joint velocity limits used (0, 1]
  /// Largest change of any arm joint between consecutive human-path waypoints (rad): beyond it the
  /// IK has changed branch and the waypoint is not used; after 5 in a row the path is left for a
  /// transit.
  double max_joint_step = 0.5;
  /// Moves between subtasks (and from the start state) go up by this much, across, and down.
  double transit_height = 0.15;      ///< m
};

/// One state of the robot trajectory.
struct TrajectoryPoint {
  double t = 0;                 ///< s from the start of the plan
  Eigen::VectorXd q_arm;        ///< rad
  Eigen::VectorXd q_hand;       ///< rad or m
  Eigen::VectorXd qd_arm;       ///< rad/s
  Eigen::VectorXd qd_hand;
  int subtask = 0;              ///< 1-based; 0 before the first pregrasp
  /// "pregrasp", "approach", "grasp", "manipulation", "skill", "ungrasp", "depart".
  std::string phase;
  int frame = -1;               ///< the recording frame it follows, or -1 for planned states
};

/// A skill-library call in place of a raw motion (Kang §7.9): `turn_screw` with its parameters.
struct SkillCall {
  std::string name;             ///< "turn_screw"
  int subtask = 0;
  double t_start = 0;           ///< s on the plan's clock; the trajectory holds meanwhile
  double duration = 0;          ///< s (as the human took)
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();  ///< a point on the axis (the grasp centre)
  double turns = 0;             ///< signed about axis_W
  double frequency_hz = 0;
};

struct SubtaskPlanSummary {
  int subtask = 0;
  bool feasible = false;
  std::string reason;           ///< one line when infeasible
  /// m over its trajectory's checked states (holding excluded for the grasped object); not the
  /// trial states the repulsion and the transit rejected
  double min_clearance = 0;
  double max_repulsion = 0;     ///< m applied to human-path waypoints
  int checked_states = 0;
};

struct RobotPlan {
  /// False when any subtask is infeasible; `reason` names the first ("subtask 2: grasp pose
  /// unreachable by the arm"). An infeasible plan keeps its summaries but no trajectory points.
  bool feasible = false;
  std::string reason;
  std::vector<std::string> arm_joint_names;
  std::vector<std::string> hand_joint_names;
  std::vector<TrajectoryPoint> points;  ///< strictly increasing t
  std::vector<SkillCall> skills;
  std::vector<SubtaskPlanSummary> subtasks;
  double duration = 0;                  ///< s
};

/// Kang §7.5: plans the whole task (see the file comment). Throws InputError for inconsistent
/// input (sizes, frames out of range or out of order, non-rigid poses, a system without its models
/// or IK); an unreachable pose or a collision is not an error: the plan comes back infeasible with
/// the reason.
RobotPlan PlanRobotTask(const ArmHandSystem& system, const PlanInput& input, const ClearanceFunction& clearance,
                        const PlanParams& params = {});

/// The hand base pose X_WB of the system at an arm configuration.
Eigen::Isometry3d CalcHandBasePose(const ArmHandSystem& system, const Eigen::VectorXd& q_arm);

}  // namespace pbd
