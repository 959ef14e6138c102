#pragma once
// The translator's grasp results (Kang §7.3–§7.8): how the human virtual fingers map onto a robot
// hand's fingers (local functional mapping, §7.4), and the robot grasp that the physical mapping
// produces (power §7.7, fingertip precision §7.8) with its quality measures (§7.3.2, §7.8.3, and the
// Ferrari–Canny wrench-space ε that today's grasp planners report). Plain data shared by
// core/functional_mapping, core/power_grasp, core/precision_grasp, core/grasp_quality and the
// trajectory planner. Units: m, rad, N; W the world frame.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pbd {

/// Kang §7.4.2, Fig. 73: one human virtual finger and the robot fingers (or palm) that play it.
struct VirtualFingerAssignment {
  std::vector<int> human_fingers;   ///< the VF's real fingers, ascending (0 palm ... 5 little)
  double cohesive_index = 1.0;      ///< C_VF of the human VF (§5.6.1)
  bool palm = false;                ///< played by the robot palm (the VF is the human palm)
  std::vector<int> robot_fingers;   ///< indices into RobotHandDeclaration::fingers (empty for the palm)
};

/// Kang §7.4: the local functional mapping of one grasp onto one hand.
struct FunctionalMapping {
  std::vector<VirtualFingerAssignment> assignments;  ///< in the order of the human VFs
  std::vector<int> unused_fingers;   ///< robot fingers that play no VF (kept open, out of the way)
  /// Non-fatal remarks (e.g. "secondary VF cohesive index 0.91 > primary 0.85: kept the VF composition").
  std::vector<std::string> notes;
};

/// One contact of the robot hand with the object.
struct RobotContact {
  int finger = -1;    ///< index into RobotHandDeclaration::fingers; -1 the palm
  int link = -1;      ///< index into RobotModel::links()
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  ///< the contact point on the object surface (m)
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  ///< outward object normal there (unit)
  double gap = 0.0;   ///< signed link-to-surface distance (m): > 0 apart, < 0 penetrating
};

/// Quality measures of a robot grasp (§7.3.2, §7.8.3).
struct RobotGraspQuality {
  /// Yoshikawa's manipulability √det(J Jᵀ) of the stacked fingertip (contact) Jacobians.
  double manipulability = 0.0;
  /// Chiu's compatibility index with w = 1 along the contact normals, 10 along the tangents (§7.8.3).
  double compatibility = 0.0;
  /// Ferrari–Canny ε: radius of the largest origin-centred ball inside the convex hull of the
  /// contact wrenches (friction cones; torques scaled by 1 / the object's radius); 0 when the
  /// origin is not strictly inside (no force closure).
  double epsilon = 0.0;
  bool force_closure = false;
};

/// Which physical mapping produced a grasp.
enum class RobotGraspKind { kPower, kPrecision };

/// "power", "precision".
const char* RobotGraspKindName(RobotGraspKind kind);

/// A robot grasp: hand pose and posture, contacts, quality, and whether it can be executed.
struct MappedGrasp {
  RobotGraspKind kind = RobotGraspKind::kPower;
  /// False when the mapping could not produce an executable grasp; `reason` then says why in one
  /// line ("no collision-free approach within 30° of the human approach", "joint 'th2' at its limit
  /// before the distal link touched", ...). An infeasible grasp is never silently partial.
  bool feasible = false;
  std::string reason;
  FunctionalMapping functional;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< the hand's base (root link) pose
  Eigen::VectorXd q;                                        ///< the hand's positions (RobotModel q)
  std::vector<RobotContact> contacts;
  RobotGraspQuality quality;
  /// The deepest penetration of any hand link into the object (m, ≥ 0; 0 when none).
  double max_penetration = 0.0;
  /// Iterations or evaluations the search used (diagnostics).
  int iterations = 0;
};

}  // namespace pbd
