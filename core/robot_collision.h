#pragma once
// Kang §7.6 collision model of a posed robot hand: every finger link as conical frusta with
// hemispherical caps ("finger segments"), the palm as convex polyhedra, the object as its mesh
// (CollisionObject: exact distances with nearest points and normals) and as oriented surface
// points (the thesis's point-inclusion test), and finger–finger checks by the §7.6 union-of-spheres
// scheme applied both ways. How each link's collision geometry becomes these shapes is in
// docs/translator.md "Collision model (§7.6)". Units: m; W the world frame, L a link frame, O the
// object frame. No FCL type appears here (FCL stays inside core/collision.cc).

#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/collision.h"
#include "core/robot_model.h"
#include "core/surface_sampling.h"

namespace pbd {

/// Kang §7.6: a finger segment, the conical frustum with hemispherical caps = the convex hull of the
/// spheres (p_A, radius_a) and (p_B, radius_b). p_A = p_B is a sphere.
struct FingerSegment {
  Eigen::Vector3d p_A = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();
  double radius_a = 0.0;  ///< m, ≥ 0
  double radius_b = 0.0;  ///< m, ≥ 0
};

/// Exact signed distance (m) from p to the segment's surface: < 0 inside (minus the depth), > 0
/// outside. When one end sphere contains the other, the larger sphere's distance.
double CalcSegmentSignedDistance(const FingerSegment& segment, const Eigen::Vector3d& p);

/// The segment moved by X_AB (its points given in B, result in A).
FingerSegment TransformSegment(const Eigen::Isometry3d& X_AB, const FingerSegment& segment_B);

/// Kang §7.6 finger–finger test: segment 1 as a union of spheres centred on its spine (at most
/// min(radius)/2, and at most 1 mm, apart; radii interpolated along it), each shrunk to its centre
/// while segment 2 is expanded by that radius (a point-inclusion test); then the roles swapped.
/// True when any sphere comes closer than `margin` (m) to the other segment.
bool CheckSegmentsCollide(const FingerSegment& segment1, const FingerSegment& segment2, double margin = 0.0);

/// A convex polyhedron: its vertices and its face planes (unit outward normal n, offset d: the
/// signed plane distance of p is n·p + d).
struct ConvexPolyhedron {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector4d> planes;  ///< (n_x, n_y, n_z, d)
};

/// max over faces of (n·p + d) (m): ≤ 0 inside (then minus the depth, exact for a box), > 0
/// outside (a lower bound on the Euclidean distance, exact where the nearest feature is a face).
double CalcPolyhedronPlaneDistance(const ConvexPolyhedron& polyhedron, const Eigen::Vector3d& p);

/// The polyhedron moved by X_AB.
ConvexPolyhedron TransformPolyhedron(const Eigen::Isometry3d& X_AB, const ConvexPolyhedron& polyhedron_B);

/// Box of full extents `size` centred at the origin of its frame (8 corners, 6 planes).
ConvexPolyhedron MakeBoxPolyhedron(const Eigen::Vector3d& size);

enum class RobotLinkRole { kPalm, kFinger, kOther };

/// One link's collision shapes, in its link frame L (in W once posed).
struct LinkCollisionShapes {
  int link = -1;
  RobotLinkRole role = RobotLinkRole::kOther;
  int finger = -1;  ///< index into RobotHandDeclaration::fingers for a finger link, else -1
  std::vector<FingerSegment> segments;
  std::vector<ConvexPolyhedron> polyhedra;
  /// Used by the finger–finger test only: a finger link's box as its §7.6 frustum (the box itself,
  /// in `polyhedra`, answers the object queries).
  std::vector<FingerSegment> clearance_segments;
};

/// A posed hand: link poses and every link's shapes in W (indexed like RobotModel::links()).
struct PosedRobotHand {
  std::vector<Eigen::Isometry3d> X_WL;
  std::vector<LinkCollisionShapes> links;
  /// Link pairs (i < j) of two fingers that FindFingerCollisions skips: those in contact at the
  /// hand's lower, mid and upper postures alike — touching by construction (neighbouring finger
  /// bases of a compact hand), as an SRDF's "adjacent" disabled collisions.
  std::vector<std::pair<int, int>> ignored_pairs;
};

/// Proximity of one link to the object, in W.
struct LinkObjectProximity {
  int link = -1;
  /// Signed separation (m): > 0 apart, < 0 penetrating by that much. A palm polyhedron crossing the
  /// surface reports −(the deepest object surface point inside it) when oriented points are given,
  /// else 0 (CollisionObject gives no depth for convex shapes).
  double distance = 0.0;
  bool penetrating = false;
  Eigen::Vector3d p_W_object = Eigen::Vector3d::Zero();  ///< nearest point on the object surface
  Eigen::Vector3d p_W_link = Eigen::Vector3d::Zero();    ///< nearest point on the link
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();        ///< outward object normal at p_W_object
};

/// An object surface point included in (or within a tolerance of) a link's shapes.
struct IncludedPoint {
  int index = -1;         ///< into the oriented points given
  double distance = 0.0;  ///< the point's signed distance to the link's shapes (m; < 0 inside)
};

/// The §7.6 collision model of a robot hand, built once per RobotModel (links' geometry converted to
/// segments and polyhedra in their link frames); immutable.
class RobotCollisionModel {
 public:
  /// Rules (docs/translator.md): palm links → convex polyhedra, finger links → finger segments
  /// (except boxes: the box as a polyhedron for the object queries and its segment, in
  /// clearance_segments, for the finger–finger test — a flat jaw's circumscribed frustum stands up
  /// to half its width proud of its face), other links → polyhedra for boxes and meshes, segments
  /// for spheres, cylinders, capsules.
  /// Geometry → segment: cylinder / capsule → its axis and radius (a cylinder's flat ends become
  /// caps: conservative by at most the radius); sphere → zero length; box → along its longest axis
  /// between the centres of the two end faces, radius the half-diagonal of the cross-section; mesh →
  /// along the principal axis of its vertices (largest covariance eigenvector), ends at the extreme
  /// projections, radii at each end the smallest that contain every vertex. Geometry → polyhedron:
  /// box → 8 corners; cylinder → circumscribed 12-gon prism (capsule: spanning the caps); sphere →
  /// circumscribed cube; mesh → the box of its vertices along their principal axes. Links without
  /// geometry have no shapes. A model without a hand declaration (an arm) has only kOther links.
  /// Finger link pairs that collide at the lower, mid and upper postures alike are recorded as
  /// touching by construction (PosedRobotHand::ignored_pairs).
  static RobotCollisionModel Make(const RobotModel& model);
  /// The pairs FindFingerCollisions skips (PosedRobotHand::ignored_pairs).
  const std::vector<std::pair<int, int>>& ignored_pairs() const { return ignored_pairs_; }

  const RobotModel& model() const { return *model_; }
  const std::vector<LinkCollisionShapes>& links() const { return links_; }

  /// Poses every link for positions q with the base at X_WB. PBD_DEMAND: q sized and finite.
  PosedRobotHand Pose(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q) const;
  /// Re-poses the shapes of `posed` from its X_WL (after the caller changed X_WL).
  void UpdateShapes(PosedRobotHand* posed) const;

 private:
  const RobotModel* model_ = nullptr;
  std::vector<LinkCollisionShapes> links_;
  std::vector<std::pair<int, int>> ignored_pairs_;
};

/// Kang §7.6: proximity of a posed link to the object mesh at X_WO (segments: exact capsule
/// distances, a frustum with unequal radii split into sub-capsules of the larger radius of each
/// piece, at most 0.5 mm conservative; polyhedra: the convex distance). `points_W` (oriented
/// surface points already in W; may be empty) give a crossing polyhedron its depth. A link without
/// shapes reports +infinity.
LinkObjectProximity CalcLinkObjectProximity(const LinkCollisionShapes& link_W, const CollisionObject& object,
                                            const Eigen::Isometry3d& X_WO,
                                            const std::vector<OrientedPoint>& points_W = {});

/// How far a posed link's lowest point is above the plane z_W = support_z (m; < 0: under it; +inf
/// for a link without shapes): its segments' end spheres and its polyhedra's vertices.
double CalcLinkSupportGap(const LinkCollisionShapes& link_W, double support_z);

/// Kang §7.6 point inclusion: the object points (in W) whose signed distance to the link's shapes is
/// at most `tolerance` (m), in index order.
std::vector<IncludedPoint> FindIncludedPoints(const LinkCollisionShapes& link_W,
                                              const std::vector<OrientedPoint>& points_W, double tolerance);

/// Kang §7.6: pairs (link a < link b) of links of different fingers whose segments collide
/// (CheckSegmentsCollide with `margin`), ascending.
std::vector<std::pair<int, int>> FindFingerCollisions(const PosedRobotHand& posed, double margin = 0.0);

/// True when a segment of finger link `link` collides with a segment of a link of another finger.
bool CheckFingerLinkCollides(const PosedRobotHand& posed, int link, double margin = 0.0);

}  // namespace pbd
