// Kang §7.6 collision model: the frustum-with-caps distance by hand and against the union-of-balls
// definition, capsule / palm distances to a box object at known gaps (CollisionObject), point
// inclusion, the union-of-spheres finger–finger test, and the link-geometry conversion rules.
#include "core/robot_collision.h"

#include <cmath>
#include <limits>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/geometry.h"
#include "core/primitive_shapes.h"

namespace pbd {
namespace {

FingerSegment Seg(Eigen::Vector3d a, Eigen::Vector3d b, double ra, double rb) {
  FingerSegment s;
  s.p_A = a;
  s.p_B = b;
  s.radius_a = ra;
  s.radius_b = rb;
  return s;
}

TEST(RobotCollisionTest, FrustumDistanceByHand) {
  // A = 0 (r 20 mm), B = 0.1 z (r 10 mm): sin α = 0.1, the side line n·P − r1, n = (cos α, sin α).
  const FingerSegment s = Seg(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.1), 0.02, 0.01);
  const double cos_a = std::sqrt(0.99);
  EXPECT_NEAR(CalcSegmentSignedDistance(s, Eigen::Vector3d(0, 0, 0.05)), 0.05 * 0.1 - 0.02, 1e-15);  // inside
  EXPECT_NEAR(CalcSegmentSignedDistance(s, Eigen::Vector3d(0.03, 0, 0.05)), 0.03 * cos_a + 0.005 - 0.02,
              1e-15);
  EXPECT_NEAR(CalcSegmentSignedDistance(s, Eigen::Vector3d(0, 0, 0.12)), 0.01, 1e-15);    // beyond cap B
  EXPECT_NEAR(CalcSegmentSignedDistance(s, Eigen::Vector3d(0, 0, -0.03)), 0.01, 1e-15);   // behind cap A
  EXPECT_NEAR(CalcSegmentSignedDistance(s, Eigen::Vector3d(0, 0.025, 0)), 0.005, 1e-15);  // cap A, radially
  // One end sphere containing the other: the large sphere.
  const FingerSegment big = Seg(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.005, 0, 0), 0.02, 0.01);
  EXPECT_NEAR(CalcSegmentSignedDistance(big, Eigen::Vector3d(0, 0.05, 0)), 0.03, 1e-15);
  // A sphere (zero length).
  const FingerSegment ball = Seg(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3), 0.01, 0.01);
  EXPECT_NEAR(CalcSegmentSignedDistance(ball, Eigen::Vector3d(1, 2, 3.05)), 0.04, 1e-15);
}

// The link's lowest point above a support plane: the lower end sphere of a tilted frustum, or a
// polyhedron's lowest vertex, whichever is lower.
TEST(RobotCollisionTest, SupportGapIsTheLowestPointAboveThePlane) {
  LinkCollisionShapes link;
  EXPECT_EQ(CalcLinkSupportGap(link, 0.0), std::numeric_limits<double>::infinity());
  link.segments.push_back({Eigen::Vector3d(0, 0, 0.10), Eigen::Vector3d(0.05, 0, 0.20), 0.012, 0.008});
  EXPECT_NEAR(CalcLinkSupportGap(link, 0.05), 0.10 - 0.012 - 0.05, 1e-12);
  ConvexPolyhedron poly;
  poly.vertices = {Eigen::Vector3d(0, 0, 0.09), Eigen::Vector3d(0.01, 0, 0.07), Eigen::Vector3d(0, 0.01, 0.08)};
  link.polyhedra.push_back(poly);
  EXPECT_NEAR(CalcLinkSupportGap(link, 0.05), 0.02, 1e-12);
  EXPECT_NEAR(CalcLinkSupportGap(link, 0.08), -0.01, 1e-12);  // under it
}

TEST(RobotCollisionTest, FrustumDistanceMatchesUnionOfBalls) {
  // Outside, the hull of two balls is the union of the balls B(c(t), r(t)): min_t |p − c(t)| − r(t).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.08, 0.12);
  const FingerSegment s =
      Seg(Eigen::Vector3d(0.01, -0.01, 0), Eigen::Vector3d(0.02, 0.03, 0.06), 0.015, 0.006);
  int outside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    double brute = 1e9;
    for (int k = 0; k <= 20000; ++k) {
      const double t = k / 20000.0;
      brute = std::min(
          brute, (p - (s.p_A + t * (s.p_B - s.p_A))).norm() - (s.radius_a + t * (s.radius_b - s.radius_a)));
    }
    const double d = CalcSegmentSignedDistance(s, p);
    if (brute > 0) {
      ++outside;
      EXPECT_NEAR(d, brute, 1e-7) << p.transpose();
    } else {
      EXPECT_LE(d, 1e-7) << p.transpose();
    }
  }
  EXPECT_GT(outside, 1500);
  // Equal radii: the capsule's axis distance minus the radius.
  const FingerSegment c = Seg(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.05, 0.02, -0.01), 0.008, 0.008);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    Eigen::Vector3d cp, cq;
    const double axis = CalcClosestPointsOfSegments(p, p, c.p_A, c.p_B, &cp, &cq);
    EXPECT_NEAR(CalcSegmentSignedDistance(c, p), axis - 0.008, 1e-12);
  }
}

class BoxObjectTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = MakeBox(0.1, 0.1, 0.1);  // z ∈ [0, 0.1], footprint centred at O
    object_ = std::make_unique<CollisionObject>(CollisionObject::Make(mesh_, "box"));
    X_WO_ =
        Eigen::Translation3d(0.3, -0.2, 0.5) * Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized());
    SurfaceSamplingParams sp;
    sp.spacing = 0.003;
    for (OrientedPoint p : CalcOrientedSurfacePoints(mesh_, sp)) {
      p.p_OP = X_WO_ * p.p_OP;
      p.n_O = X_WO_.linear() * p.n_O;
      points_W_.push_back(p);
    }
  }
  Eigen::Vector3d W(const Eigen::Vector3d& p_O) const { return X_WO_ * p_O; }

  TriangleMesh mesh_;
  std::unique_ptr<CollisionObject> object_;
  Eigen::Isometry3d X_WO_;
  std::vector<OrientedPoint> points_W_;
};

TEST_F(BoxObjectTest, CapsuleFingerAtKnownDistance) {
  LinkCollisionShapes finger;
  finger.link = 3;
  finger.role = RobotLinkRole::kFinger;
  // Axis 28 mm above the top face, radius 8 mm: gap 20 mm; nearest object point on the top face.
  finger.segments.push_back(Seg(W({-0.02, 0.01, 0.128}), W({0.03, 0.01, 0.128}), 0.008, 0.008));
  const LinkObjectProximity p = CalcLinkObjectProximity(finger, *object_, X_WO_);
  EXPECT_EQ(p.link, 3);
  EXPECT_NEAR(p.distance, 0.020, 1e-9);
  EXPECT_FALSE(p.penetrating);
  EXPECT_NEAR((p.n_W - X_WO_.linear() * Eigen::Vector3d::UnitZ()).norm(), 0, 1e-9);
  EXPECT_NEAR((X_WO_.inverse() * p.p_W_object).z(), 0.1, 1e-9);
  EXPECT_NEAR((p.p_W_link - p.p_W_object).norm(), 0.020, 1e-9);
  // Lowered by 25 mm: 5 mm deep.
  finger.segments[0] = Seg(W({-0.02, 0.01, 0.103}), W({0.03, 0.01, 0.103}), 0.008, 0.008);
  const LinkObjectProximity q = CalcLinkObjectProximity(finger, *object_, X_WO_);
  EXPECT_TRUE(q.penetrating);
  EXPECT_NEAR(q.distance, -0.005, 1e-9);
  // A tapered finger (radii 8 → 4 mm) tip-down over the top face: the 4 mm cap 6 mm above it, to
  // within the 0.5 mm sub-capsule split.
  finger.segments[0] = Seg(W({0, 0, 0.15}), W({0, 0, 0.11}), 0.008, 0.004);
  const LinkObjectProximity t = CalcLinkObjectProximity(finger, *object_, X_WO_);
  EXPECT_LE(t.distance, 0.006 + 1e-9);
  EXPECT_GE(t.distance, 0.0055 - 1e-9);
  // No shapes: infinitely far.
  EXPECT_TRUE(std::isinf(CalcLinkObjectProximity(LinkCollisionShapes{}, *object_, X_WO_).distance));
}

TEST_F(BoxObjectTest, PalmPolyhedronDistanceAndDepth) {
  LinkCollisionShapes palm;
  palm.role = RobotLinkRole::kPalm;
  Eigen::Isometry3d X_OP = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.13));
  palm.polyhedra.push_back(TransformPolyhedron(X_WO_ * X_OP, MakeBoxPolyhedron({0.06, 0.06, 0.02})));
  // Bottom face 20 mm above the top face.
  const LinkObjectProximity p = CalcLinkObjectProximity(palm, *object_, X_WO_, points_W_);
  EXPECT_NEAR(p.distance, 0.020, 1e-7);
  EXPECT_FALSE(p.penetrating);
  EXPECT_TRUE(FindIncludedPoints(palm, points_W_, 0.019).empty());
  EXPECT_FALSE(FindIncludedPoints(palm, points_W_, 0.0201).empty());
  // Sunk 5 mm into the top face: depth from the oriented points inside it.
  X_OP.translation().z() = 0.105;
  palm.polyhedra[0] = TransformPolyhedron(X_WO_ * X_OP, MakeBoxPolyhedron({0.06, 0.06, 0.02}));
  const LinkObjectProximity q = CalcLinkObjectProximity(palm, *object_, X_WO_, points_W_);
  EXPECT_TRUE(q.penetrating);
  EXPECT_NEAR(q.distance, -0.005, 1e-9);
  const std::vector<IncludedPoint> inside = FindIncludedPoints(palm, points_W_, 0.0);
  // Every included point lies on the top face under the palm (|x|, |y| ≤ 30 mm).
  ASSERT_FALSE(inside.empty());
  for (const IncludedPoint& ip : inside) {
    const Eigen::Vector3d p_O = X_WO_.inverse() * points_W_[ip.index].p_OP;
    EXPECT_NEAR(p_O.z(), 0.1, 1e-9);
    EXPECT_LE(std::abs(p_O.x()), 0.03 + 1e-9);
    EXPECT_LE(std::abs(p_O.y()), 0.03 + 1e-9);
    // 5 mm deep under the palm, less within 5 mm of its sides (the nearest face is then a side).
    const double side = std::min(0.03 - std::abs(p_O.x()), 0.03 - std::abs(p_O.y()));
    EXPECT_NEAR(ip.distance, -std::min(0.005, side), 1e-9);
  }
  // Without points the crossing polyhedron reports 0 (CollisionObject has no convex depth).
  EXPECT_NEAR(CalcLinkObjectProximity(palm, *object_, X_WO_).distance, 0.0, 1e-12);
}

TEST(RobotCollisionTest, PolyhedronPlaneDistance) {
  const ConvexPolyhedron box = MakeBoxPolyhedron({0.02, 0.04, 0.06});
  EXPECT_EQ(box.vertices.size(), 8u);
  EXPECT_EQ(box.planes.size(), 6u);
  EXPECT_NEAR(CalcPolyhedronPlaneDistance(box, {0, 0, 0}), -0.01, 1e-15);
  EXPECT_NEAR(CalcPolyhedronPlaneDistance(box, {0, 0.05, 0}), 0.03, 1e-15);
  const Eigen::Isometry3d X(Eigen::Translation3d(1, 0, 0) *
                            Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const ConvexPolyhedron moved = TransformPolyhedron(X, box);
  EXPECT_NEAR(CalcPolyhedronPlaneDistance(moved, {1.05, 0, 0}), 0.03, 1e-12);  // box y now along W x
  EXPECT_NEAR(CalcPolyhedronPlaneDistance(moved, {1, 0.03, 0}), 0.02, 1e-12);
}

TEST(RobotCollisionTest, FingerFingerUnionOfSpheres) {
  const FingerSegment a = Seg({0, 0, 0}, {0.05, 0, 0}, 0.005, 0.005);
  // Parallel, axes 9 mm apart (radii 5 + 5): overlap; 11 mm: clear; margin 2 mm: collide.
  EXPECT_TRUE(CheckSegmentsCollide(a, Seg({0, 0.009, 0}, {0.05, 0.009, 0}, 0.005, 0.005)));
  EXPECT_FALSE(CheckSegmentsCollide(a, Seg({0, 0.011, 0}, {0.05, 0.011, 0}, 0.005, 0.005)));
  EXPECT_TRUE(CheckSegmentsCollide(a, Seg({0, 0.011, 0}, {0.05, 0.011, 0}, 0.005, 0.005), 0.002));
  // Crossed at right angles above each other.
  EXPECT_TRUE(CheckSegmentsCollide(a, Seg({0.025, -0.03, 0.0075}, {0.025, 0.03, 0.0075}, 0.003, 0.003)));
  EXPECT_FALSE(CheckSegmentsCollide(a, Seg({0.025, -0.03, 0.0085}, {0.025, 0.03, 0.0085}, 0.003, 0.003)));
  // Tapered tip to tapered tip, both ways give the same answer.
  const FingerSegment b = Seg({0.1, 0, 0}, {0.06, 0, 0}, 0.008, 0.002);
  EXPECT_FALSE(CheckSegmentsCollide(a, b));  // 10 mm gap of axes vs 7 mm of radii
  const FingerSegment c = Seg({0.1, 0, 0}, {0.056, 0, 0}, 0.008, 0.002);
  EXPECT_TRUE(CheckSegmentsCollide(a, c));  // 6 mm < 7 mm
  EXPECT_TRUE(CheckSegmentsCollide(c, a));
}

// A palm box, a finger of two links (cylinder, then box) on a revolute joint, and a second finger
// with a mesh link, to check the geometry rules and the posing.
RobotModel MakeCollisionTestHand() {
  std::vector<RobotLink> links(4);
  links[0].name = "palm";
  RobotGeometry box;
  box.shape = RobotShape::kBox;
  box.size = {0.08, 0.06, 0.02};
  links[0].collisions.push_back(box);
  links[1].name = "f1_proximal";
  RobotGeometry cyl;
  cyl.shape = RobotShape::kCylinder;
  cyl.size = {0.008, 0.04, 0};
  cyl.X_LG = Eigen::Translation3d(0, 0, 0.02);
  links[1].collisions.push_back(cyl);
  links[2].name = "f1_distal";
  RobotGeometry slab;
  slab.shape = RobotShape::kBox;
  slab.size = {0.01, 0.05, 0.02};
  links[2].visuals.push_back(slab);  // no collisions: the visuals are used
  links[3].name = "f2";
  RobotGeometry mesh;
  mesh.shape = RobotShape::kMesh;
  mesh.mesh = std::make_shared<const TriangleMesh>(MakeBox(0.01, 0.01, 0.06));
  links[3].collisions.push_back(mesh);
  std::vector<RobotJoint> joints(3);
  joints[0].name = "j1";
  joints[0].type = RobotJointType::kRevolute;
  joints[0].parent_link = 0;
  joints[0].child_link = 1;
  joints[0].X_PJ = Eigen::Translation3d(0.04, 0, 0.01);
  joints[0].axis_J = Eigen::Vector3d::UnitY();
  joints[0].lower = 0;
  joints[0].upper = 1.5;
  joints[0].velocity_limit = 1;
  joints[1].name = "j2";
  joints[1].type = RobotJointType::kFixed;
  joints[1].parent_link = 1;
  joints[1].child_link = 2;
  joints[1].X_PJ = Eigen::Translation3d(0, 0, 0.05);
  joints[2].name = "j3";
  joints[2].type = RobotJointType::kFixed;
  joints[2].parent_link = 0;
  joints[2].child_link = 3;
  joints[2].X_PJ = Eigen::Translation3d(-0.04, 0, 0.01);
  RobotHandDeclaration hand;
  RobotFinger f1;
  f1.name = "f1";
  f1.role = RobotFingerRole::kPrimary;
  f1.links = {1, 2};
  RobotFinger f2;
  f2.name = "f2";
  f2.links = {3};
  hand.fingers = {f1, f2};
  hand.palm_links = {0};
  hand.pivot_link = 0;
  return RobotModel::Make("test_hand", links, joints, hand, std::nullopt, "test_hand");
}

bool SameSegmentEnds(const FingerSegment& s, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  return ((s.p_A - a).norm() < tol && (s.p_B - b).norm() < tol) ||
         ((s.p_A - b).norm() < tol && (s.p_B - a).norm() < tol);
}

TEST(RobotCollisionTest, GeometryRulesAndPosing) {
  const RobotModel model = MakeCollisionTestHand();
  const RobotCollisionModel cm = RobotCollisionModel::Make(model);
  ASSERT_EQ(cm.links().size(), 4u);
  const LinkCollisionShapes& palm = cm.links()[model.FindLink("palm")];
  EXPECT_EQ(palm.role, RobotLinkRole::kPalm);
  ASSERT_EQ(palm.polyhedra.size(), 1u);
  EXPECT_EQ(palm.polyhedra[0].vertices.size(), 8u);
  EXPECT_TRUE(palm.segments.empty());
  // Cylinder → its axis and radius.
  const LinkCollisionShapes& prox = cm.links()[model.FindLink("f1_proximal")];
  EXPECT_EQ(prox.role, RobotLinkRole::kFinger);
  EXPECT_EQ(prox.finger, 0);
  ASSERT_EQ(prox.segments.size(), 1u);
  EXPECT_TRUE(SameSegmentEnds(prox.segments[0], {0, 0, 0}, {0, 0, 0.04}, 1e-12));
  EXPECT_DOUBLE_EQ(prox.segments[0].radius_a, 0.008);
  // Box → its longest axis (y), radius the half-diagonal of the 10 × 20 mm cross-section, for the
  // finger–finger test; the box itself for the object.
  const LinkCollisionShapes& dist = cm.links()[model.FindLink("f1_distal")];
  EXPECT_TRUE(dist.segments.empty());
  ASSERT_EQ(dist.clearance_segments.size(), 1u);
  EXPECT_TRUE(SameSegmentEnds(dist.clearance_segments[0], {0, -0.025, 0}, {0, 0.025, 0}, 1e-12));
  EXPECT_NEAR(dist.clearance_segments[0].radius_a, 0.5 * std::hypot(0.01, 0.02), 1e-15);
  ASSERT_EQ(dist.polyhedra.size(), 1u);
  EXPECT_NEAR(CalcPolyhedronPlaneDistance(dist.polyhedra[0], {0, 0.03, 0}), 0.005, 1e-15);
  // Mesh → principal axis (z, 0..60 mm), radii containing the corners: the half-diagonal 7.07 mm.
  const LinkCollisionShapes& f2 = cm.links()[model.FindLink("f2")];
  ASSERT_EQ(f2.segments.size(), 1u);
  EXPECT_TRUE(SameSegmentEnds(f2.segments[0], {0, 0, 0}, {0, 0, 0.06}, 1e-9));
  EXPECT_NEAR(f2.segments[0].radius_a, std::hypot(0.005, 0.005), 1e-9);
  EXPECT_NEAR(f2.segments[0].radius_b, std::hypot(0.005, 0.005), 1e-9);
  for (const Eigen::Vector3d& v : MakeBox(0.01, 0.01, 0.06).vertices)
    EXPECT_LE(CalcSegmentSignedDistance(f2.segments[0], v), 1e-12);

  // Posed: joint j1 at 90° about y swings the proximal link's +z onto the palm's +x.
  const Eigen::Isometry3d X_WB(Eigen::Translation3d(0, 0, 1));
  Eigen::VectorXd q(1);
  q << M_PI / 2;
  const PosedRobotHand posed = cm.Pose(X_WB, q);
  const FingerSegment& s = posed.links[model.FindLink("f1_proximal")].segments[0];
  EXPECT_TRUE(SameSegmentEnds(s, {0.04, 0, 1.01}, {0.08, 0, 1.01}, 1e-12));
  // The two fingers (f1 pointing along +x, f2 along +z at x = −40 mm) do not collide; folded back
  // over the palm (q = 1.5 rad, ~86°, the limit) still not: 80 mm apart.
  EXPECT_TRUE(FindFingerCollisions(posed).empty());
  EXPECT_FALSE(CheckFingerLinkCollides(posed, model.FindLink("f1_proximal")));
}

TEST(RobotCollisionTest, FingerCollisionsBetweenFingersOnly) {
  const RobotModel model = MakeCollisionTestHand();
  const RobotCollisionModel cm = RobotCollisionModel::Make(model);
  PosedRobotHand posed = cm.Pose(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(1));
  // Move f2 onto f1's proximal link: they collide, and links of one finger never count.
  posed.X_WL[model.FindLink("f2")] =
      posed.X_WL[model.FindLink("f1_proximal")] * Eigen::Translation3d(0.01, 0, 0);
  cm.UpdateShapes(&posed);
  const auto pairs = FindFingerCollisions(posed);
  const int a = model.FindLink("f1_proximal"), b = model.FindLink("f2");
  ASSERT_EQ(pairs.size(), 2u);  // f2 against both of f1's links (the distal slab starts at 50 mm)
  EXPECT_EQ(pairs[0], std::make_pair(std::min(a, b), std::max(a, b)));
  EXPECT_TRUE(CheckFingerLinkCollides(posed, a));
  EXPECT_TRUE(CheckFingerLinkCollides(posed, b));
  EXPECT_FALSE(CheckFingerLinkCollides(posed, model.FindLink("palm")));
}

TEST(RobotCollisionTest, PairsTouchingAtEveryPostureAreSkipped) {
  // f2 moved onto f1's proximal link in the model itself: in contact at the lower, mid and upper
  // postures alike, so touching by construction — recorded and skipped.
  RobotModel model = MakeCollisionTestHand();
  std::vector<RobotLink> links = model.links();
  std::vector<RobotJoint> joints = model.joints();
  for (RobotJoint& j : joints) {
    if (j.name == "j3") j.X_PJ = Eigen::Translation3d(0.05, 0, 0.01);  // f2 beside f1's base
  }
  const RobotModel touching = RobotModel::Make("touching", links, joints, *model.hand(), std::nullopt, "touching");
  const RobotCollisionModel cm = RobotCollisionModel::Make(touching);
  const int a = touching.FindLink("f1_proximal"), b = touching.FindLink("f2");
  ASSERT_EQ(cm.ignored_pairs().size(), 1u);
  EXPECT_EQ(cm.ignored_pairs()[0], std::make_pair(std::min(a, b), std::max(a, b)));
  const PosedRobotHand posed = cm.Pose(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Constant(1, 0.7));
  EXPECT_TRUE(FindFingerCollisions(posed).empty());
  EXPECT_FALSE(CheckFingerLinkCollides(posed, b));
  // The test hand's fingers apart at rest: nothing recorded, a collision made by moving is found.
  EXPECT_TRUE(RobotCollisionModel::Make(model).ignored_pairs().empty());
}

TEST(RobotCollisionTest, AnArmHasOnlyOtherLinks) {
  // A model without a hand declaration (an arm, for the planner's clearance checks): every link
  // is kOther, its cylinders segments, its boxes polyhedra.
  std::vector<RobotLink> links(1);
  links[0].name = "base";
  RobotGeometry cyl;
  cyl.shape = RobotShape::kCylinder;
  cyl.size = Eigen::Vector3d(0.05, 0.4, 0);
  RobotGeometry box;
  box.shape = RobotShape::kBox;
  box.size = Eigen::Vector3d(0.1, 0.1, 0.1);
  links[0].visuals = {cyl, box};
  const RobotModel arm = RobotModel::Make("arm", links, {}, std::nullopt, std::nullopt, "arm");
  const RobotCollisionModel cm = RobotCollisionModel::Make(arm);
  ASSERT_EQ(cm.links().size(), 1u);
  EXPECT_EQ(cm.links()[0].role, RobotLinkRole::kOther);
  EXPECT_EQ(cm.links()[0].finger, -1);
  EXPECT_EQ(cm.links()[0].segments.size(), 1u);
  EXPECT_EQ(cm.links()[0].polyhedra.size(), 1u);
}

}  // namespace
}  // namespace pbd
