#pragma once
// Kinematic and geometric model of a robot arm, hand or gripper (Kang §7.4.1, §7.6, §7.7.1): a tree
// of rigid links joined by fixed, revolute and prismatic joints, with visual and collision geometry
// per link, and — for a hand — the declaration of its primary fingers, secondary fingers, palm and
// pivot frame that the grasp mapping needs. Built by the io loaders (URDF, the kinematic subset of
// MJCF; docs/robots.md) or in code; immutable and shared read-only once made.
//
// Frames: B is the robot's base (its root link's frame); L a link frame; J a joint frame. A joint
// places its child link at X_PC(q) = X_PJ · Motion(q) · X_JC, where Motion(q) is a rotation by q about
// `axis_J` (revolute) or a translation by q along it (prismatic). URDF: X_JC = identity (the child's
// frame is the joint frame). MJCF: X_PJ = body pose · joint position, X_JC = its inverse offset.
// Units: m, rad, m/s, rad/s.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/mesh.h"

namespace pbd {

enum class RobotJointType { kFixed, kRevolute, kPrismatic };

/// "fixed", "revolute", "prismatic".
const char* RobotJointTypeName(RobotJointType type);

enum class RobotShape { kBox, kSphere, kCylinder, kCapsule, kMesh };

/// "box", "sphere", "cylinder", "capsule", "mesh".
const char* RobotShapeName(RobotShape shape);

/// One piece of link geometry in its own frame G, placed in the link at X_LG.
struct RobotGeometry {
  RobotShape shape = RobotShape::kBox;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
  /// box: full extents along x, y, z of G (m); sphere: (radius, 0, 0); cylinder and capsule:
  /// (radius, length of the cylindrical part along z of G, 0), centred on G's origin; mesh: unused.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// kMesh: the triangles in G, scale already applied (m). Shared between links that use one file.
  std::shared_ptr<const TriangleMesh> mesh;
  /// Where the mesh came from (the resolved file path), for messages and the renderer; else empty.
  std::string mesh_source;
  /// Display colour (linear RGB in [0, 1]).
  Eigen::Vector3d rgb = Eigen::Vector3d(0.7, 0.7, 0.72);
};

struct RobotLink {
  std::string name;
  int parent_joint = -1;                 ///< index into joints(); -1 for the root link
  std::vector<int> child_joints;         ///< indices into joints()
  std::vector<RobotGeometry> visuals;
  std::vector<RobotGeometry> collisions; ///< empty: the visuals are used for collision
};

/// A joint whose value follows another: q = multiplier · q_source + offset (URDF <mimic>, MJCF
/// joint equality constraints with a linear polynomial).
struct RobotMimic {
  int source_joint = -1;  ///< index into joints() of an actuated joint
  double multiplier = 1.0;
  double offset = 0.0;
};

struct RobotJoint {
  std::string name;
  RobotJointType type = RobotJointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< joint frame in the parent link
  Eigen::Isometry3d X_JC = Eigen::Isometry3d::Identity();  ///< child link frame in the joint frame
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();       ///< unit (revolute / prismatic)
  double lower = 0.0;           ///< rad or m (lower ≤ upper; both finite for a movable joint)
  double upper = 0.0;
  double velocity_limit = 0.0;  ///< rad/s or m/s (> 0 for a movable joint)
  std::optional<RobotMimic> mimic;
  /// Index of this joint's value in the position vector q, or -1 (fixed or mimic joints).
  int position_index = -1;
};

/// Kang §7.4.1: a finger is primary (plays the thumb: secures and manipulates) or secondary (the
/// other fingers: secure the hold against the palm and the primary finger).
enum class RobotFingerRole { kPrimary, kSecondary };

/// "primary", "secondary".
const char* RobotFingerRoleName(RobotFingerRole role);

struct RobotFinger {
  std::string name;
  RobotFingerRole role = RobotFingerRole::kSecondary;
  std::vector<int> links;      ///< its links, proximal to distal (indices into links())
  /// Its joints' indices into q, proximal to distal. Given to Make: indices in the caller's joint
  /// order (remapped if Make sorts), or empty to have Make derive them from `links` (the actuated
  /// parent joints of the links; a mimic joint contributes its source).
  std::vector<int> positions;
  int tip_link = -1;           ///< the link holding the fingertip (Make: -1 means links.back())
  Eigen::Vector3d p_LT = Eigen::Vector3d::Zero();  ///< fingertip contact point in tip_link (m)
  double tip_radius = 0.0;     ///< radius of the fingertip pad around p_LT (m, ≥ 0)
};

/// What a hand or gripper declares for the grasp mapping (Kang §7.4.1, §7.7.1).
struct RobotHandDeclaration {
  std::vector<RobotFinger> fingers;  ///< ≥ 1 primary; a parallel-jaw gripper has 1 primary + 1 secondary
  std::vector<int> palm_links;       ///< ≥ 1 (indices into links())
  /// Kang §7.7.1: the pivot frame on the palm surface between the fingers: z points away from the
  /// palm, x from the primary finger(s) towards the others. Placed in pivot_link at X_LP.
  int pivot_link = -1;
  Eigen::Isometry3d X_LP = Eigen::Isometry3d::Identity();
};

/// An arm declares the link the hand is mounted on.
struct RobotArmDeclaration {
  int flange_link = -1;                                       ///< index into links()
  Eigen::Isometry3d X_LF = Eigen::Isometry3d::Identity();     ///< flange frame F in that link
};

/// The whole model. Construct with Make (validates); then read-only.
class RobotModel {
 public:
  /// Checks and indexes the tree: unique non-empty link and joint names; every joint names existing
  /// parent and child links; exactly one root (a link that is no joint's child); every other link
  /// the child of exactly one joint; no cycles (every link reachable from the root); unit axes;
  /// movable joints with finite lower ≤ upper and velocity_limit > 0; mimic sources actuated
  /// joints; rigid transforms; geometry sizes finite and ≥ 0, meshes valid; hand and arm
  /// declarations referring to existing links and positions, the hand with ≥ 1 primary finger and
  /// ≥ 1 palm link. Reorders nothing given in topological order; otherwise sorts links and joints
  /// topologically (root first), remapping every index. Assigns position indices to actuated
  /// (non-fixed, non-mimic) joints in joint order. `source` names the description in messages.
  /// Throws InputError "<source>: <what>: expected <...>, got <...>".
  static RobotModel Make(std::string name, std::vector<RobotLink> links, std::vector<RobotJoint> joints,
                         std::optional<RobotHandDeclaration> hand, std::optional<RobotArmDeclaration> arm,
                         const std::string& source);

  const std::string& name() const { return name_; }
  const std::vector<RobotLink>& links() const { return links_; }
  const std::vector<RobotJoint>& joints() const { return joints_; }
  const std::optional<RobotHandDeclaration>& hand() const { return hand_; }
  const std::optional<RobotArmDeclaration>& arm() const { return arm_; }

  /// Number of entries of q (actuated joints).
  int num_positions() const { return static_cast<int>(position_joints_.size()); }
  /// The joint index of each entry of q.
  const std::vector<int>& position_joints() const { return position_joints_; }
  /// Names of the entries of q, in order.
  std::vector<std::string> PositionNames() const;
  Eigen::VectorXd LowerLimits() const;
  Eigen::VectorXd UpperLimits() const;
  Eigen::VectorXd VelocityLimits() const;
  /// Midway between the limits (Kang §7.4.1 "mid-posture").
  Eigen::VectorXd MidPositions() const;

  /// Index of the link / joint with that name; throws InputError "<model>: no link '<name>'".
  int FindLink(const std::string& name) const;
  int FindJoint(const std::string& name) const;

  /// The value of every joint (fixed: 0; mimic: from its source) for positions q.
  /// PBD_DEMAND: q.size() == num_positions(), finite.
  Eigen::VectorXd ExpandJointValues(const Eigen::VectorXd& q) const;

  /// Forward kinematics: X_WL of every link (indexed like links()) for positions q with the base at
  /// X_WB. PBD_DEMAND: q sized and finite.
  std::vector<Eigen::Isometry3d> CalcLinkPoses(const Eigen::VectorXd& q,
                                               const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity()) const;

  /// Geometric Jacobian (6 × num_positions; rows: angular velocity then linear velocity of the
  /// point, both in W) of point p_LP fixed in `link`, from poses CalcLinkPoses(q, X_WB) and the
  /// same q. Columns of joints not on the path from the root to `link` are zero; a mimic joint adds
  /// multiplier × its column to its source's.
  Eigen::Matrix<double, 6, Eigen::Dynamic> CalcJacobian(const std::vector<Eigen::Isometry3d>& X_WL,
                                                        const Eigen::VectorXd& q, int link,
                                                        const Eigen::Vector3d& p_LP) const;

  /// The links from the root to `link` inclusive, root first.
  std::vector<int> CalcPathFromRoot(int link) const;

  /// True when every entry of q lies within its joint's limits (± tolerance).
  bool WithinLimits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;

 private:
  std::string name_;
  std::vector<RobotLink> links_;
  std::vector<RobotJoint> joints_;
  std::optional<RobotHandDeclaration> hand_;
  std::optional<RobotArmDeclaration> arm_;
  std::vector<int> position_joints_;
};

/// Motion(q) of a joint (identity for a fixed joint), in the joint frame.
Eigen::Isometry3d CalcJointMotion(const RobotJoint& joint, double value);

}  // namespace pbd
