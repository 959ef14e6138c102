#include "core/precision_grasp.h"

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/core/contact_support.h"
#include "core/primitive_shapes.h"
#include "core/robot_collision.h"

namespace pbd {
namespace {

// ---------------------------------------------------------------- F_c (§7.8.1)

TEST(PrecisionGraspTest, ContactFrameFollowsThesisFormulasAndSignRule) {
  // p_c0 = 0, p_c1 = (2, 1, 0), p_c2 = (2, −1, 0): c = ½(0 + (2, 0, 0)) = (1, 0, 0), l = (4, 0, 0).
  // Π: z = 0, v = ±z. (v × l̂)·(p_c2 − p_c0) = (±y)·(2, −1, 0) = ∓1: only v = −z passes → n = −z.
  const ContactFrame f = CalcContactFrame({0, 0, 0}, {{2, 1, 0}, {2, -1, 0}});
  EXPECT_NEAR((f.c - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((f.l - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((f.n - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((f.m - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);  // m = n × l
  // Swapping the last two points flips n (and m).
  const ContactFrame g = CalcContactFrame({0, 0, 0}, {{2, -1, 0}, {2, 1, 0}});
  EXPECT_NEAR((g.n - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((g.m - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);
  // X_WC: origin c, columns (l, m, n), a rotation.
  const Eigen::Isometry3d X = f.X_WC();
  EXPECT_NEAR((X.translation() - f.c).norm(), 0.0, 1e-12);
  EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-12);
}

TEST(PrecisionGraspTest, ContactFrameOfNonCoplanarPoints) {
  const Eigen::Vector3d p0(0.1, 0.2, 0.3);
  const std::vector<Eigen::Vector3d> pi = {{0.2, 0.25, 0.31}, {0.22, 0.15, 0.29}, {0.18, 0.1, 0.33}};
  const ContactFrame f = CalcContactFrame(p0, pi);
  const Eigen::Vector3d mean = (pi[0] + pi[1] + pi[2]) / 3.0;
  EXPECT_NEAR((f.c - 0.5 * (p0 + mean)).norm(), 0.0, 1e-12);
  const Eigen::Vector3d l = pi[0] + pi[1] + pi[2] - 3.0 * p0;
  EXPECT_NEAR((f.l - (l - l.dot(f.n) * f.n).normalized()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(f.l.dot(f.n), 0.0, 1e-12);
  EXPECT_NEAR((f.l.cross(f.m) - f.n).norm(), 0.0, 1e-12);
  EXPECT_GT(f.n.cross(f.l).dot(pi.back() - p0), 0.0);  // the sign rule, with l̂ ⊥ n
}

TEST(PrecisionGraspTest, ContactFrameOfTwoPointsUsesFallbackNormal) {
  const ContactFrame f = CalcContactFrame({0, 0, 0}, {{0, 0.05, 0}}, Eigen::Vector3d(0, 0.3, 1));
  EXPECT_NEAR((f.l - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);
  // v = the fallback made ⊥ l = z; (z × y)·(0, 0.05, 0) = 0 is not > 0 → n = −z.
  EXPECT_NEAR((f.n - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
  // The rule cannot decide for two points; given a point inside the object, n points at it from
  // c (the palm, behind c, stays outside), whichever side that is.
  const Eigen::Vector3d above(0, 0.025, 0.02), below(0, 0.025, -0.02);
  const ContactFrame up = CalcContactFrame({0, 0, 0}, {{0, 0.05, 0}}, Eigen::Vector3d(0, 0.3, 1), &above);
  EXPECT_NEAR((up.n - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((up.l.cross(up.m) - up.n).norm(), 0.0, 1e-12);
  const ContactFrame down = CalcContactFrame({0, 0, 0}, {{0, 0.05, 0}}, Eigen::Vector3d(0, 0.3, 1), &below);
  EXPECT_NEAR((down.n - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
  // Where the rule decides, the inside point does not override it.
  const ContactFrame ruled = CalcContactFrame({0, 0, 0}, {{2, 1, 0}, {2, -1, 0}}, Eigen::Vector3d::UnitZ(), &above);
  EXPECT_NEAR((ruled.n - CalcContactFrame({0, 0, 0}, {{2, 1, 0}, {2, -1, 0}}).n).norm(), 0.0, 1e-12);
  EXPECT_THROW(
      {
        try {
          CalcContactFrame({0, 0, 0}, {});
        } catch (const InputError& e) {
          EXPECT_STREQ(e.what(), "contact frame: contacts: expected at least 2 points, got 1");
          throw;
        }
      },
      InputError);
  EXPECT_THROW(CalcContactFrame({0, 0, 0}, {{1, 0, 0}, {-1, 0, 0}}), InputError);  // l = 0
}

// ---------------------------------------------------------------- §7.8.2

std::vector<OrientedPoint> BoxPoints(double x, double y, double z, double spacing = 0.0025) {
  SurfaceSamplingParams p;
  p.spacing = spacing;
  return CalcOrientedSurfacePoints(MakeBox(x, y, z), p);
}

TEST(PrecisionGraspTest, CullingOnABoxKeepsSideFacesAndVerticalEdges) {
  const std::vector<OrientedPoint> points = BoxPoints(0.04, 0.04, 0.04);
  // Π normal 20° from z in the xz plane: top/bottom faces (|n·z-face| = 0.94) culled, side faces
  // (0.34, 0) kept; vertical edges (|(±.71, ±.71, 0)·n| = 0.24 ≤ cos 75° = 0.26) kept, horizontal
  // edges (≥ 0.42) culled; corners never.
  const Eigen::Vector3d n(std::sin(DegToRad(20)), 0, std::cos(DegToRad(20)));
  const std::vector<int> kept = CullSurfacePoints(points, n);
  std::vector<bool> is_kept(points.size(), false);
  for (int i : kept) is_kept[static_cast<std::size_t>(i)] = true;
  int side_faces = 0;
  int vertical_edges = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const OrientedPoint& p = points[i];
    if (p.kind == SurfacePointKind::kCorner) {
      EXPECT_FALSE(is_kept[i]);
    } else if (p.kind == SurfacePointKind::kFace) {
      const bool side = std::abs(p.n_O.z()) < 1e-6;
      EXPECT_EQ(is_kept[i], side) << i;
      side_faces += side;
    } else {
      const bool vertical = std::abs(p.n_O.z()) < 1e-6;
      EXPECT_EQ(is_kept[i], vertical) << i;
      vertical_edges += vertical;
    }
  }
  EXPECT_GT(side_faces, 100);
  EXPECT_GT(vertical_edges, 20);
  // With θ_f = 75° the ±x faces (|n_f·n| = 0.34 > cos 75°) go too; the ±y faces (0) stay.
  PrecisionGraspParams tight;
  tight.face_cull_angle = DegToRad(75);
  int y_faces = 0;
  for (int i : CullSurfacePoints(points, n, tight)) {
    const OrientedPoint& p = points[static_cast<std::size_t>(i)];
    if (p.kind == SurfacePointKind::kFace) {
      EXPECT_NEAR(std::abs(p.n_O.y()), 1.0, 1e-9);
      ++y_faces;
    }
  }
  EXPECT_GT(y_faces, 50);
}

TEST(PrecisionGraspTest, LineSpacedPointsAreEquallySpacedOverTheHumanExtent) {
  // Three real fingers of one VF, not evenly placed along x.
  const std::vector<Eigen::Vector3d> human = {{0, 0, 0}, {0.02, 0, 0}, {0.05, 0, 0}};
  const std::vector<Eigen::Vector3d> three = CalcLineSpacedPoints(human, 3);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_NEAR((three[0] - Eigen::Vector3d(0, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((three[1] - Eigen::Vector3d(0.025, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((three[2] - Eigen::Vector3d(0.05, 0, 0)).norm(), 0.0, 1e-12);
  const std::vector<Eigen::Vector3d> four = CalcLineSpacedPoints(human, 4);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR((four[static_cast<std::size_t>(i + 1)] - four[static_cast<std::size_t>(i)]).norm(), 0.05 / 3, 1e-12);
  }
  // Directed from the first towards the last point.
  const std::vector<Eigen::Vector3d> reversed = CalcLineSpacedPoints({human[2], human[1], human[0]}, 2);
  EXPECT_NEAR(reversed[0].x(), 0.05, 1e-12);
  EXPECT_NEAR(reversed[1].x(), 0.0, 1e-12);
  // Off-line points: the spaced points lie on the fitted line through the centroid.
  const std::vector<Eigen::Vector3d> noisy = {{0, 0.001, 0}, {0.03, -0.002, 0}, {0.06, 0.001, 0}};
  const std::vector<Eigen::Vector3d> one = CalcLineSpacedPoints(noisy, 1);
  EXPECT_NEAR((one[0] - Eigen::Vector3d(0.03, 0, 0)).norm(), 0.0, 1e-12);
}

// Distance of a point on the +x face of a box centred on its footprint to the face's edges.
double XFaceEdgeDistance(const Eigen::Vector3d& p, double half_y, double height) {
  return std::min({half_y - std::abs(p.y()), height - p.z(), p.z()});
}

TEST(PrecisionGraspTest, FaceContactKeepsOneCentimetreFromTheEdges) {
  const std::vector<OrientedPoint> points = BoxPoints(0.06, 0.06, 0.06);
  const std::vector<int> candidates = CullSurfacePoints(points, Eigen::Vector3d::UnitZ());
  // Hypothesis 3 mm from the +x face's edge at y = 3 cm.
  const int i = FindContactSurfacePoint(points, candidates, {0.03, 0.027, 0.03});
  ASSERT_GE(i, 0);
  const OrientedPoint& p = points[static_cast<std::size_t>(i)];
  EXPECT_EQ(p.kind, SurfacePointKind::kFace);
  EXPECT_NEAR(p.n_O.x(), 1.0, 1e-9);
  const double edge = XFaceEdgeDistance(p.p_OP, 0.03, 0.06);
  EXPECT_GE(edge, 0.01 - 0.0015);  // β_m, up to the sampling of the edges
  EXPECT_LE(edge, 0.01 + 0.003);   // the nearest such point: about β_m, not deeper
  EXPECT_NEAR(p.p_OP.z(), 0.03, 0.003);
  // Away from the edges the nearest point is taken as it is.
  const int j = FindContactSurfacePoint(points, candidates, {0.03, 0.0, 0.03});
  EXPECT_LT((points[static_cast<std::size_t>(j)].p_OP - Eigen::Vector3d(0.03, 0, 0.03)).norm(), 0.003);
  EXPECT_EQ(FindContactSurfacePoint(points, {}, {0, 0, 0}), -1);
}

TEST(PrecisionGraspTest, NarrowFaceContactIsCentredBetweenOppositeEdges) {
  // The +x face is 1.5 cm wide along y: no point keeps 1 cm from both long edges. The hypothesis
  // lies 1.5 mm from an edge: faces are favoured over that edge.
  const std::vector<OrientedPoint> points = BoxPoints(0.04, 0.015, 0.06, 0.002);
  const std::vector<int> candidates = CullSurfacePoints(points, Eigen::Vector3d::UnitZ());
  const int i = FindContactSurfacePoint(points, candidates, {0.02, 0.006, 0.03});
  ASSERT_GE(i, 0);
  const OrientedPoint& p = points[static_cast<std::size_t>(i)];
  EXPECT_NEAR(p.n_O.x(), 1.0, 1e-9);
  EXPECT_LT(std::abs(p.p_OP.y()), 0.0015);  // centred (sampling-limited)
  EXPECT_NEAR(p.p_OP.z(), 0.03, 0.004);
}

// ---------------------------------------------------------------- the whole §7.8 mapping

RobotGeometry CapsuleAlongZ(double length, double radius) {
  RobotGeometry g;
  g.shape = RobotShape::kCapsule;
  g.size = Eigen::Vector3d(radius, length, 0);
  g.X_LG.translation() = Eigen::Vector3d(0, 0, 0.5 * length);
  return g;
}

constexpr double kFingerRadius = 0.007;

// A palm (box under z = 0, pivot at its centre: z up, x from the thumb to the fingers) with a thumb
// at x = −5 cm and two fingers at x = +5 cm, y = ∓2 cm, pointing up along z; each finger an
// abduction joint (about x) and 2 (or, redundant, 3) flexion joints curling towards the palm centre.
RobotModel MakePrecisionTestHand(bool redundant) {
  std::vector<RobotLink> links(1);
  links[0].name = "palm";
  RobotGeometry palm;
  palm.shape = RobotShape::kBox;
  palm.size = Eigen::Vector3d(0.13, 0.07, 0.02);
  palm.X_LG.translation() = Eigen::Vector3d(0, 0, -0.01);
  links[0].visuals.push_back(palm);
  std::vector<RobotJoint> joints;
  RobotHandDeclaration hand;
  hand.palm_links = {0};
  hand.pivot_link = 0;
  const std::vector<double> lengths = redundant ? std::vector<double>{0.035, 0.025, 0.02} : std::vector<double>{0.04, 0.035};
  const std::vector<std::string> names = {"thumb", "index", "middle"};
  const std::vector<Eigen::Vector3d> bases = {{-0.05, 0, 0}, {0.05, -0.02, 0}, {0.05, 0.02, 0}};
  int position = 0;
  for (int f = 0; f < 3; ++f) {
    RobotFinger finger;
    finger.name = names[static_cast<std::size_t>(f)];
    finger.role = f == 0 ? RobotFingerRole::kPrimary : RobotFingerRole::kSecondary;
    const Eigen::Vector3d flex_axis = f == 0 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d(-Eigen::Vector3d::UnitY());
    int parent = 0;
    for (std::size_t s = 0; s <= lengths.size(); ++s) {
      RobotLink link;
      link.name = finger.name + "_" + std::to_string(s);
      if (s > 0) link.visuals.push_back(CapsuleAlongZ(lengths[s - 1], kFingerRadius));
      links.push_back(link);
      const int child = static_cast<int>(links.size()) - 1;
      RobotJoint joint;
      joint.type = RobotJointType::kRevolute;
      joint.parent_link = parent;
      joint.child_link = child;
      joint.velocity_limit = 1.0;
      if (s == 0) {
        joint.name = finger.name + "_abd";
        joint.X_PJ.translation() = bases[static_cast<std::size_t>(f)];
        joint.axis_J = Eigen::Vector3d::UnitX();
        joint.lower = -0.3;
        joint.upper = 0.3;
      } else {
        joint.name = finger.name + "_flex" + std::to_string(s);
        joint.X_PJ.translation() = Eigen::Vector3d(0, 0, s == 1 ? 0.0 : lengths[s - 2]);
        joint.axis_J = flex_axis;
        joint.lower = s == 1 ? -0.2 : 0.0;
        joint.upper = s == 1 ? 1.2 : 1.4;
      }
      joints.push_back(joint);
      finger.links.push_back(child);
      finger.positions.push_back(position++);
      parent = child;
    }
    finger.tip_link = parent;
    finger.p_LT = Eigen::Vector3d(0, 0, lengths.back());
    finger.tip_radius = kFingerRadius;
    hand.fingers.push_back(finger);
  }
  return RobotModel::Make(redundant ? "test hand 4dof" : "test hand", links, joints, hand, std::nullopt, "test hand");
}

FunctionalMapping ThumbAndTwoFingers() {
  FunctionalMapping mapping;
  VirtualFingerAssignment thumb;
  thumb.human_fingers = {1};
  thumb.robot_fingers = {0};
  VirtualFingerAssignment fingers;
  fingers.human_fingers = {2, 3};
  fingers.robot_fingers = {1, 2};
  mapping.assignments = {thumb, fingers};
  return mapping;
}

// A human fingertip (distal segment) contact.
ContactPoint HumanTip(int finger, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  return testing::MakeContact(finger, 2, p, n.normalized());
}

struct Scene {
  TriangleMesh mesh;
  CollisionObject object;
  std::vector<OrientedPoint> points;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
};

Scene MakeScene(TriangleMesh mesh) {
  SurfaceSamplingParams sampling;
  sampling.spacing = 0.0025;
  std::vector<OrientedPoint> points = CalcOrientedSurfacePoints(mesh, sampling);
  CollisionObject object = CollisionObject::Make(mesh, "object");
  Scene s{std::move(mesh), std::move(object), std::move(points), Eigen::Isometry3d::Identity()};
  s.X_WO.translation() = Eigen::Vector3d(0.3, -0.1, 0.05);
  s.X_WO.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return s;
}

// Independent checks of a mapped grasp with the test hand's capsules and palm box.
void ExpectValidGrasp(const RobotModel& hand, const Scene& scene, const PrecisionGraspResult& r) {
  const MappedGrasp& g = r.grasp;
  ASSERT_TRUE(g.feasible) << g.reason;
  EXPECT_EQ(g.kind, RobotGraspKind::kPrecision);
  EXPECT_TRUE(g.reason.empty());
  EXPECT_TRUE(hand.WithinLimits(g.q));
  ASSERT_EQ(g.contacts.size(), 3u);
  const Eigen::Isometry3d X_OW = scene.X_WO.inverse();
  const std::vector<Eigen::Isometry3d> X_WL = hand.CalcLinkPoses(g.q, g.X_WB);
  for (const RobotContact& c : g.contacts) {
    const RobotFinger& f = hand.hand()->fingers[static_cast<std::size_t>(c.finger)];
    const Eigen::Vector3d p_OT = X_OW * (X_WL[static_cast<std::size_t>(f.tip_link)] * f.p_LT);
    const double gap = scene.object.CalcPointDistance(p_OT).distance - f.tip_radius;
    EXPECT_LE(std::abs(gap), 0.002) << f.name;
    EXPECT_NEAR(gap, c.gap, 1e-9);
    EXPECT_LE(scene.object.CalcPointDistance(X_OW * c.p_WC).distance, 1e-6);  // on the surface
  }
  // No link penetrates the object; the tip capsules rest on it (≤ 0.5 mm overlap).
  for (std::size_t i = 1; i < hand.links().size(); ++i) {
    for (const RobotGeometry& geo : hand.links()[i].visuals) {
      const Eigen::Isometry3d X_OG = X_OW * X_WL[i] * geo.X_LG;
      const Eigen::Vector3d a = X_OG * Eigen::Vector3d(0, 0, -0.5 * geo.size.y());
      const Eigen::Vector3d b = X_OG * Eigen::Vector3d(0, 0, 0.5 * geo.size.y());
      const SurfaceDistance d = scene.object.CalcCapsuleDistance(a, b, geo.size.x());
      bool tip = false;
      for (const RobotFinger& f : hand.hand()->fingers) tip = tip || f.tip_link == static_cast<int>(i);
      EXPECT_GE(d.distance, tip ? -0.0005 : 0.0) << hand.links()[i].name;
    }
  }
  std::vector<Eigen::Vector3d> palm;
  const RobotGeometry& box = hand.links()[0].visuals[0];
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner(((k & 1) ? 0.5 : -0.5) * box.size.x(), ((k & 2) ? 0.5 : -0.5) * box.size.y(),
                                 ((k & 4) ? 0.5 : -0.5) * box.size.z());
    palm.push_back(X_OW * X_WL[0] * box.X_LG * corner);
  }
  EXPECT_FALSE(scene.object.CheckConvexCollision(palm));
  // The optimisation improves the criterion over the initial posture.
  EXPECT_GT(r.initial_compatibility, 0.0);
  EXPECT_GE(r.compatibility, r.initial_compatibility);
  EXPECT_GT(g.quality.compatibility, 0.0);
  EXPECT_GT(g.quality.manipulability, 0.0);
  EXPECT_TRUE(g.quality.force_closure);
  EXPECT_GT(g.quality.epsilon, 0.0);
}

// The human pinch on a box / cylinder in O: thumb on −x, index (+y) and middle (−y) on +x, 4 cm up.
std::vector<ContactPoint> HumanPinch(const Scene& scene, double half_width) {
  const Eigen::Isometry3d& X = scene.X_WO;
  const Eigen::Matrix3d R = X.linear();
  return {HumanTip(1, X * Eigen::Vector3d(-half_width, 0, 0.04), R * Eigen::Vector3d(-1, 0, 0)),
          HumanTip(2, X * Eigen::Vector3d(half_width, 0.012, 0.04), R * Eigen::Vector3d(1, 0, 0)),
          HumanTip(3, X * Eigen::Vector3d(half_width, -0.012, 0.04), R * Eigen::Vector3d(1, 0, 0))};
}

TEST(PrecisionGraspTest, EstimatedContactsLieOnTheSideFacesWithMargin) {
  const RobotModel hand = MakePrecisionTestHand(false);
  const Scene scene = MakeScene(MakeBox(0.04, 0.04, 0.08));
  const RobotContactEstimate e =
      EstimateRobotContacts(hand, ThumbAndTwoFingers(), HumanPinch(scene, 0.02), scene.points, scene.X_WO);
  ASSERT_TRUE(e.failure.empty()) << e.failure;
  ASSERT_EQ(e.fingers.size(), 3u);
  EXPECT_EQ(e.fingers[0], 0);
  EXPECT_EQ(e.primary_count, 1);
  EXPECT_NEAR(std::abs(e.plane_normal_W.dot(scene.X_WO.linear() * Eigen::Vector3d::UnitZ())), 1.0, 1e-9);
  const Eigen::Isometry3d X_OW = scene.X_WO.inverse();
  const Eigen::Vector3d thumb = X_OW * e.p_W[0];
  EXPECT_NEAR(thumb.x(), -0.02, 1e-9);
  EXPECT_NEAR(thumb.z(), 0.04, 0.003);
  for (int k = 1; k < 3; ++k) {
    const Eigen::Vector3d p = X_OW * e.p_W[static_cast<std::size_t>(k)];
    EXPECT_NEAR(p.x(), 0.02, 1e-9);
    EXPECT_GE(XFaceEdgeDistance(p, 0.02, 0.08), 0.0085);  // 1.2 cm from the centre → the margin
    EXPECT_LE(std::abs(p.y()), 0.0105);
  }
  // Robot fingers ordered by their tips along the pivot's y: index (y = −2 cm) plays the human index (+y in O).
  EXPECT_EQ(e.fingers[1], 1);
  EXPECT_GT((X_OW * e.p_W[1]).y(), 0.0);
}

TEST(PrecisionGraspTest, ThreeFingerHandGraspsABox) {
  const RobotModel hand = MakePrecisionTestHand(false);
  const Scene scene = MakeScene(MakeBox(0.04, 0.04, 0.08));
  const PrecisionGraspResult r = CalcPrecisionGrasp(hand, ThumbAndTwoFingers(), HumanPinch(scene, 0.02), scene.object,
                                                    scene.points, scene.X_WO, Eigen::Vector3d(0, 0, 0.04));
  ExpectValidGrasp(hand, scene, r);
  // The hand approaches from above: the pivot's z (out of the palm) points down the box's z (Π is
  // fitted to the sampled contacts, so tilted by a few degrees).
  EXPECT_LT((scene.X_WO.inverse().linear() * r.X_WP_initial.linear().col(2)).z(), -0.9);
  EXPECT_GT(r.evaluations, 10);
}

TEST(PrecisionGraspTest, ThreeFingerHandGraspsACylinder) {
  const RobotModel hand = MakePrecisionTestHand(false);
  const Scene scene = MakeScene(MakeCylinder(0.02, 0.075, 64));
  const PrecisionGraspResult r = CalcPrecisionGrasp(hand, ThumbAndTwoFingers(), HumanPinch(scene, 0.02), scene.object,
                                                    scene.points, scene.X_WO, Eigen::Vector3d(0, 0, 0.0375));
  ExpectValidGrasp(hand, scene, r);
}

TEST(PrecisionGraspTest, RedundantFingersUseTheNullSpaceGradient) {
  const RobotModel hand = MakePrecisionTestHand(true);
  const Scene scene = MakeScene(MakeBox(0.04, 0.04, 0.08));
  const PrecisionGraspResult r = CalcPrecisionGrasp(hand, ThumbAndTwoFingers(), HumanPinch(scene, 0.02), scene.object,
                                                    scene.points, scene.X_WO, Eigen::Vector3d(0, 0, 0.04));
  ExpectValidGrasp(hand, scene, r);
  EXPECT_GT(r.compatibility, r.initial_compatibility);
}

TEST(PrecisionGraspTest, UnreachableObjectIsInfeasibleWithReason) {
  const RobotModel hand = MakePrecisionTestHand(false);
  const Scene scene = MakeScene(MakeBox(0.24, 0.04, 0.08));  // wider than the hand can open
  PrecisionGraspParams params;
  params.nm_max_evaluations = 60;
  const PrecisionGraspResult r = CalcPrecisionGrasp(hand, ThumbAndTwoFingers(), HumanPinch(scene, 0.12), scene.object,
                                                    scene.points, scene.X_WO, Eigen::Vector3d(0, 0, 0.04), params);
  EXPECT_FALSE(r.grasp.feasible);
  EXPECT_THAT(r.grasp.reason, ::testing::HasSubstr("cannot reach its contact point"));
}

TEST(PrecisionGraspTest, FingertipsCrowdedOnANarrowFaceAreInfeasible) {
  // A 4 mm plate: the secondary fingertips, spread to 1.9 cm, snap to the plate's two faces 1 cm
  // from the edge (β_m) — 4 mm apart, closer than their two 7 mm tips allow.
  const RobotModel hand = MakePrecisionTestHand(false);
  const Scene scene = MakeScene(MakeBox(0.04, 0.004, 0.08));
  const PrecisionGraspResult r = CalcPrecisionGrasp(hand, ThumbAndTwoFingers(), HumanPinch(scene, 0.02), scene.object,
                                                    scene.points, scene.X_WO, Eigen::Vector3d(0, 0, 0.04));
  EXPECT_FALSE(r.grasp.feasible);
  EXPECT_THAT(r.grasp.reason, ::testing::StartsWith("the contact points of fingers 'index' and 'middle' are "));
  EXPECT_THAT(r.grasp.reason, ::testing::EndsWith(" apart, closer than their fingertips (14 mm)"));
  EXPECT_EQ(r.estimate.p_W.size(), 2u);  // thumb and index placed; stopped at the middle finger
}

TEST(PrecisionGraspTest, MappingWithoutSecondVirtualFingerIsInfeasible) {
  const RobotModel hand = MakePrecisionTestHand(false);
  const Scene scene = MakeScene(MakeBox(0.04, 0.04, 0.08));
  FunctionalMapping only_thumb;
  only_thumb.assignments.resize(1);
  only_thumb.assignments[0].human_fingers = {1};
  only_thumb.assignments[0].robot_fingers = {0};
  const PrecisionGraspResult r = CalcPrecisionGrasp(hand, only_thumb, HumanPinch(scene, 0.02), scene.object,
                                                    scene.points, scene.X_WO, Eigen::Vector3d(0, 0, 0.04));
  EXPECT_FALSE(r.grasp.feasible);
  EXPECT_EQ(r.grasp.reason, "fewer than 2 human fingertip contacts on the virtual fingers");
  // Two human fingers, one robot finger.
  only_thumb.assignments[0].human_fingers = {1, 2};
  const PrecisionGraspResult r2 = CalcPrecisionGrasp(hand, only_thumb, HumanPinch(scene, 0.02), scene.object,
                                                     scene.points, scene.X_WO, Eigen::Vector3d(0, 0, 0.04));
  EXPECT_FALSE(r2.grasp.feasible);
  EXPECT_EQ(r2.grasp.reason, "a fingertip precision grasp needs at least 2 contact fingers");
}

TEST(PrecisionGraspTest, GraspQualityOfAKnownPosture) {
  // CalcRobotGraspQuality on the test hand: one contact on the thumb tip; J is the thumb's 3 × 3
  // linear Jacobian, whose determinant for an abduction + two flexion chain is
  // l1 l2 |sin θ3| · |l1 cos θ2 + l2 cos(θ2 + θ3)| (the tip's distance from the abduction axis x).
  const RobotModel hand = MakePrecisionTestHand(false);
  MappedGrasp g;
  g.q = Eigen::VectorXd::Zero(hand.num_positions());
  g.q[1] = 0.4;
  g.q[2] = 0.9;
  const std::vector<Eigen::Isometry3d> X_WL = hand.CalcLinkPoses(g.q);
  const RobotFinger& thumb = hand.hand()->fingers[0];
  RobotContact c;
  c.finger = 0;
  c.link = thumb.tip_link;
  c.p_WC = X_WL[static_cast<std::size_t>(thumb.tip_link)] * thumb.p_LT;
  c.n_W = Eigen::Vector3d::UnitX();
  g.contacts = {c};
  const double l1 = 0.04;
  const double l2 = 0.035;
  const double expected = l1 * l2 * std::sin(0.9) * std::abs(l1 * std::cos(0.4) + l2 * std::cos(1.3));
  const Eigen::MatrixXd j = CalcGraspJacobian(hand, g);
  ASSERT_EQ(j.rows(), 3);
  ASSERT_EQ(j.cols(), 3);
  const RobotGraspQuality q = CalcRobotGraspQuality(hand, g, Eigen::Vector3d(0, 0, 0.05), 0.05);
  EXPECT_NEAR(q.manipulability, expected, 1e-12);
  EXPECT_NEAR(q.compatibility, CalcContactCompatibilityIndex(j, {c.n_W}), 1e-12);
  EXPECT_FALSE(q.force_closure);  // one contact
  // The palm has no row; a second finger adds a block.
  RobotContact palm = c;
  palm.finger = -1;
  palm.link = 0;
  g.contacts.push_back(palm);
  EXPECT_EQ(CalcGraspJacobian(hand, g).rows(), 3);
}

TEST(PrecisionGraspTest, ModelWithoutHandThrows) {
  std::vector<RobotLink> links(1);
  links[0].name = "base";
  const RobotModel arm = RobotModel::Make("arm", links, {}, std::nullopt, std::nullopt, "arm");
  const Scene scene = MakeScene(MakeBox(0.04, 0.04, 0.08));
  EXPECT_THROW(
      {
        try {
          CalcPrecisionGrasp(arm, ThumbAndTwoFingers(), HumanPinch(scene, 0.02), scene.object, scene.points,
                             scene.X_WO, Eigen::Vector3d::Zero());
        } catch (const InputError& e) {
          EXPECT_STREQ(e.what(), "arm: precision grasp: expected a hand declaration, got none");
          throw;
        }
      },
      InputError);
}


// The scene (docs/translator.md "Precision grasps and the scene"): a table under the object leaves
// the grasp feasible and clear of it; an object pose at the release that puts the fingers under
// the table, or a wall where the hand would be, makes the grasp infeasible with the reason.
TEST(PrecisionGraspTest, TheHandKeepsClearOfTheTableAndTheOtherObjects) {
  const RobotModel hand = MakePrecisionTestHand(false);
  const Scene scene = MakeScene(MakeBox(0.04, 0.04, 0.08));
  const Eigen::Vector3d centre(0, 0, 0.04);
  const PrecisionGraspResult free = CalcPrecisionGrasp(hand, ThumbAndTwoFingers(), HumanPinch(scene, 0.02), scene.object,
                                                       scene.points, scene.X_WO, centre);
  ASSERT_TRUE(free.grasp.feasible) << free.grasp.reason;
  const RobotCollisionModel collision = RobotCollisionModel::Make(hand);
  const auto lowest = [&](const MappedGrasp& g, const Eigen::Isometry3d& move) {
    double z = std::numeric_limits<double>::infinity();
    for (const LinkCollisionShapes& link : collision.Pose(move * g.X_WB, g.q).links) z = std::min(z, CalcLinkSupportGap(link, 0.0));
    return z;
  };
  // A table at the box's base (5 cm): the grasp, 4 cm up the box, stands clear of it.
  PrecisionGraspParams table;
  table.support_z = 0.05;
  const PrecisionGraspResult on_table = CalcPrecisionGrasp(hand, ThumbAndTwoFingers(), HumanPinch(scene, 0.02), scene.object,
                                                           scene.points, scene.X_WO, centre, table);
  ExpectValidGrasp(hand, scene, on_table);
  EXPECT_GE(lowest(on_table.grasp, Eigen::Isometry3d::Identity()), *table.support_z + table.support_clearance);

  // Released 5 cm lower (the box's base 5 cm under its start): the tips would be under a table at
  // the start's base.
  PrecisionGraspParams sunk;
  sunk.support_z = 0.05;
  Eigen::Isometry3d X_WO_low = scene.X_WO;
  X_WO_low.translation().z() -= 0.05;
  sunk.also_X_WO.push_back({X_WO_low, "release", {}});
  const PrecisionGraspResult under = CalcPrecisionGrasp(hand, ThumbAndTwoFingers(), HumanPinch(scene, 0.02), scene.object,
                                                        scene.points, scene.X_WO, centre, sunk);
  EXPECT_FALSE(under.grasp.feasible);
  EXPECT_THAT(under.grasp.reason, ::testing::HasSubstr("under the table at the release"));

  // A wall filling the space above the box at the release: every hand pose meets it.
  const CollisionObject wall = CollisionObject::Make(MakeBox(0.3, 0.3, 0.1), "wall");
  Eigen::Isometry3d X_W_wall = Eigen::Isometry3d::Identity();
  X_W_wall.translation() = scene.X_WO * Eigen::Vector3d(0, 0, 0.081);
  PrecisionGraspParams walled;
  walled.also_X_WO.push_back({scene.X_WO, "release", {{&wall, X_W_wall, "wall"}}});
  const PrecisionGraspResult blocked = CalcPrecisionGrasp(hand, ThumbAndTwoFingers(), HumanPinch(scene, 0.02), scene.object,
                                                          scene.points, scene.X_WO, centre, walled);
  EXPECT_FALSE(blocked.grasp.feasible);
  EXPECT_THAT(blocked.grasp.reason, ::testing::HasSubstr("meets object 'wall' at the release"));
}

}  // namespace
}  // namespace pbd
