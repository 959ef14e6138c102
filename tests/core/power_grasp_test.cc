// Kang §7.7 power grasp on hands built in code (a palm box with one primary finger opposing two
// secondary fingers, three capsule links each; a two-jaw prismatic gripper) on a 33 mm-radius
// cylinder (assets/objects/cylinder_r33mm.obj's dimensions) and boxes: no interpenetration
// (CollisionObject / FCL), contacts within 2 mm, joint limits held, the palm touching, the fingers
// wrapping, force closure; the alignment follows the human approach; repulsion out of an initial
// collision; infeasible cases with their reasons; determinism.
#include "core/power_grasp.h"

#include <cmath>
#include <memory>
#include <limits>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/functional_mapping.h"
#include "core/primitive_shapes.h"
#include "core/units.h"

namespace pbd {
namespace {

constexpr double kPalmHalfZ = 0.01;  // palm 20 mm thick, base frame at its centre
constexpr double kFingerRadius = 0.008;

RobotGeometry CapsuleAlongX(double length, double radius) {
  RobotGeometry g;
  g.shape = RobotShape::kCapsule;
  g.size = {radius, length, 0};
  g.X_LG = Eigen::Translation3d(0.5 * length, 0, 0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY());
  return g;
}

// One finger of three capsule links, extended along its root frame's +x, flexing towards +z.
void AddFinger(const std::string& name, const Eigen::Isometry3d& X_PalmRoot, RobotFingerRole role,
               std::vector<RobotLink>* links, std::vector<RobotJoint>* joints, RobotHandDeclaration* hand) {
  const double lengths[3] = {0.045, 0.030, 0.025};
  const double uppers[3] = {DegToRad(100), DegToRad(90), DegToRad(90)};
  RobotFinger finger;
  finger.name = name;
  finger.role = role;
  int parent = 0;
  for (int k = 0; k < 3; ++k) {
    RobotLink link;
    link.name = name + "_" + std::to_string(k);
    link.collisions.push_back(CapsuleAlongX(lengths[k], kFingerRadius));
    links->push_back(link);
    const int child = static_cast<int>(links->size()) - 1;
    RobotJoint j;
    j.name = name + "_j" + std::to_string(k);
    j.type = RobotJointType::kRevolute;
    j.parent_link = parent;
    j.child_link = child;
    j.X_PJ = k == 0 ? X_PalmRoot : Eigen::Isometry3d(Eigen::Translation3d(lengths[k - 1], 0, 0));
    j.axis_J = -Eigen::Vector3d::UnitY();  // +x towards +z
    j.lower = 0;
    j.upper = uppers[k];
    j.velocity_limit = 2;
    joints->push_back(j);
    finger.links.push_back(child);
    parent = child;
  }
  finger.p_LT = Eigen::Vector3d(lengths[2], 0, 0);
  finger.tip_radius = kFingerRadius;
  hand->fingers.push_back(finger);
}

// Palm 80 × 60 × 20 mm; primary finger at the −x edge, two secondaries at the +x edge (y = ±18 mm);
// finger axes 8 mm below the palm face, so extended fingers are flush with it. Pivot: palm face
// centre, z out of the palm, x from the primary towards the secondaries.
RobotModel MakeThreeFingerPowerHand() {
  std::vector<RobotLink> links(1);
  links[0].name = "palm";
  RobotGeometry box;
  box.shape = RobotShape::kBox;
  box.size = {0.08, 0.06, 2 * kPalmHalfZ};
  links[0].collisions.push_back(box);
  std::vector<RobotJoint> joints;
  RobotHandDeclaration hand;
  const double z = kPalmHalfZ - kFingerRadius;
  AddFinger("thumb", Eigen::Translation3d(-0.04, 0, z) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()),
            RobotFingerRole::kPrimary, &links, &joints, &hand);
  AddFinger("index", Eigen::Isometry3d(Eigen::Translation3d(0.04, 0.018, z)), RobotFingerRole::kSecondary,
            &links, &joints, &hand);
  AddFinger("middle", Eigen::Isometry3d(Eigen::Translation3d(0.04, -0.018, z)), RobotFingerRole::kSecondary,
            &links, &joints, &hand);
  hand.palm_links = {0};
  hand.pivot_link = 0;
  hand.X_LP = Eigen::Translation3d(0, 0, kPalmHalfZ);
  return RobotModel::Make("three_finger", links, joints, hand, std::nullopt, "three_finger");
}

// Palm 100 × 40 × 20 mm; two capsule jaws (radius 6 mm, 60 mm long) standing on the palm face,
// sliding along ∓x: 10 mm (closed) to 45 mm (open) from the centre.
RobotModel MakeGripper() {
  std::vector<RobotLink> links(3);
  links[0].name = "palm";
  RobotGeometry box;
  box.shape = RobotShape::kBox;
  box.size = {0.1, 0.04, 2 * kPalmHalfZ};
  links[0].collisions.push_back(box);
  std::vector<RobotJoint> joints(2);
  const char* names[2] = {"jaw_a", "jaw_b"};
  RobotHandDeclaration hand;
  for (int k = 0; k < 2; ++k) {
    links[1 + k].name = names[k];
    RobotGeometry jaw;
    jaw.shape = RobotShape::kCapsule;
    jaw.size = {0.006, 0.06, 0};
    jaw.X_LG = Eigen::Translation3d(0, 0, 0.006 + 0.03);
    links[1 + k].collisions.push_back(jaw);
    joints[k].name = std::string(names[k]) + "_slide";
    joints[k].type = RobotJointType::kPrismatic;
    joints[k].parent_link = 0;
    joints[k].child_link = 1 + k;
    joints[k].X_PJ = Eigen::Translation3d(0, 0, kPalmHalfZ);
    joints[k].axis_J = Eigen::Vector3d(k == 0 ? -1 : 1, 0, 0);
    joints[k].lower = 0.010;
    joints[k].upper = 0.045;
    joints[k].velocity_limit = 0.1;
    RobotFinger f;
    f.name = names[k];
    f.role = k == 0 ? RobotFingerRole::kPrimary : RobotFingerRole::kSecondary;
    f.links = {1 + k};
    f.p_LT = Eigen::Vector3d(0, 0, 0.066);
    hand.fingers.push_back(f);
  }
  hand.palm_links = {0};
  hand.pivot_link = 0;
  hand.X_LP = Eigen::Translation3d(0, 0, kPalmHalfZ);
  return RobotModel::Make("gripper", links, joints, hand, std::nullopt, "gripper");
}

VirtualFingerConfiguration PowerConfig() {
  VirtualFingerConfiguration c;
  c.vfs = {{{0}, 1.0}, {{1}, 1.0}, {{2, 3, 4, 5}, 0.8}};
  return c;
}

struct TestObject {
  TriangleMesh mesh;
  std::unique_ptr<CollisionObject> collision;
  std::vector<OrientedPoint> points;
  PowerGraspObject object;
};

// The object with its frame O placed at X_WO; oriented points 2.5 mm apart (§7.6: 1–3 mm).
std::unique_ptr<TestObject> MakeObject(TriangleMesh mesh, const Eigen::Isometry3d& X_WO) {
  auto t = std::make_unique<TestObject>();
  t->mesh = std::move(mesh);
  t->collision = std::make_unique<CollisionObject>(CollisionObject::Make(t->mesh, "object"));
  SurfaceSamplingParams sp;
  sp.spacing = 0.0025;
  t->points = CalcOrientedSurfacePoints(t->mesh, sp);
  t->object.collision = t->collision.get();
  t->object.points = &t->points;
  t->object.X_WO = X_WO;
  return t;
}

// Cylinder r 33 mm, 120 mm long, lying along W y with its axis through (0, 0, 0).
std::unique_ptr<TestObject> MakeLyingCylinder() {
  const Eigen::Isometry3d X_WO(Eigen::Translation3d(0, -0.06, 0) *
                               Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()));
  return MakeObject(MakeCylinder(0.033, 0.12, 64), X_WO);
}

// The human hand below the object, palm up; the robot base 20 mm under the human hand frame.
// `tilt` turns the human approach direction (and the hand) about W y; `robot_tilt` adds a
// rotation of the robot placement X_HB about x (so alignment has work to do); `gap` is the robot
// palm face's start height below the cylinder's lowest line (negative: starts inside it).
PowerGraspCue MakeCue(double tilt, double robot_tilt, double gap, double lateral = 0.004) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d approach = R * Eigen::Vector3d::UnitZ();
  PowerGraspCue cue;
  cue.X_HB = Eigen::Translation3d(0, 0, -0.02) * Eigen::AngleAxisd(robot_tilt, Eigen::Vector3d::UnitX());
  // Robot palm face = H origin − 20 mm + 10 mm along the approach; put it `gap` below the cylinder.
  const Eigen::Vector3d p_face = -(0.033 + gap) * approach + R * Eigen::Vector3d(lateral, 0, 0);
  cue.X_WH_grasp.linear() = R;
  cue.X_WH_grasp.translation() = p_face + 0.01 * approach;
  cue.X_WH_before = cue.X_WH_grasp;
  cue.X_WH_before.translation() -= 0.02 * approach;  // 2 cm travelled over the last k = 2 frames
  return cue;
}

Eigen::Vector3d PivotZ(const RobotModel& model, const MappedGrasp& g) {
  const auto X_WL = model.CalcLinkPoses(g.q, g.X_WB);
  return (X_WL[model.hand()->pivot_link] * model.hand()->X_LP).linear().col(2);
}

// The acceptance invariants, checked independently of the planner's own bookkeeping.
void ExpectValidPowerGrasp(const RobotCollisionModel& cm, const TestObject& obj, const MappedGrasp& g,
                           int min_finger_contacts) {
  const RobotModel& model = cm.model();
  EXPECT_TRUE(g.feasible) << g.reason;
  EXPECT_EQ(g.kind, RobotGraspKind::kPower);
  EXPECT_TRUE(model.WithinLimits(g.q));
  EXPECT_LE(g.max_penetration, 1e-5);
  const PosedRobotHand posed = cm.Pose(g.X_WB, g.q);
  const Eigen::Isometry3d X_OW = obj.object.X_WO.inverse();
  for (const LinkCollisionShapes& l : posed.links) {
    for (const FingerSegment& s : l.segments) {  // FCL exact triangle test: no link crosses the surface
      EXPECT_FALSE(
          obj.collision->CheckCapsuleCollision(X_OW * s.p_A, X_OW * s.p_B, std::max(s.radius_a, s.radius_b)))
          << model.links()[l.link].name;
      EXPECT_FALSE(obj.collision->CalcPointDistance(X_OW * s.p_A).penetrating);
    }
    for (const ConvexPolyhedron& p : l.polyhedra) {
      std::vector<Eigen::Vector3d> v;
      for (const Eigen::Vector3d& x : p.vertices) v.push_back(X_OW * x);
      EXPECT_FALSE(obj.collision->CheckConvexCollision(v)) << model.links()[l.link].name;
    }
  }
  bool palm = false;
  std::set<int> finger_links;
  for (const RobotContact& c : g.contacts) {
    EXPECT_LE(c.gap, 0.002);
    EXPECT_GE(c.gap, -1e-5);
    // The contact point lies on the object surface.
    EXPECT_LT(std::abs(obj.collision->CalcPointDistance(X_OW * c.p_WC).distance), 1e-4);
    EXPECT_NEAR(c.n_W.norm(), 1, 1e-9);
    palm = palm || c.finger == -1;
    if (c.finger >= 0) finger_links.insert(c.link);
  }
  EXPECT_TRUE(palm);
  EXPECT_GE(static_cast<int>(finger_links.size()), min_finger_contacts);
  EXPECT_GT(g.quality.epsilon, 0);
  EXPECT_TRUE(g.quality.force_closure);
}

class PowerGraspTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    hand_ = new RobotModel(MakeThreeFingerPowerHand());
    gripper_ = new RobotModel(MakeGripper());
    hand_cm_ = new RobotCollisionModel(RobotCollisionModel::Make(*hand_));
    gripper_cm_ = new RobotCollisionModel(RobotCollisionModel::Make(*gripper_));
    cylinder_ = MakeLyingCylinder().release();
  }
  static void TearDownTestSuite() {
    delete cylinder_;
    delete gripper_cm_;
    delete hand_cm_;
    delete gripper_;
    delete hand_;
  }
  static RobotModel* hand_;
  static RobotModel* gripper_;
  static RobotCollisionModel* hand_cm_;
  static RobotCollisionModel* gripper_cm_;
  static TestObject* cylinder_;
};
RobotModel* PowerGraspTest::hand_ = nullptr;
RobotModel* PowerGraspTest::gripper_ = nullptr;
RobotCollisionModel* PowerGraspTest::hand_cm_ = nullptr;
RobotCollisionModel* PowerGraspTest::gripper_cm_ = nullptr;
TestObject* PowerGraspTest::cylinder_ = nullptr;

TEST_F(PowerGraspTest, ExtendedPosture) {
  std::vector<int> closing;
  const Eigen::VectorXd q = CalcExtendedPosture(*hand_, &closing);
  EXPECT_TRUE(q.isApproxToConstant(0.0));  // every flexion joint at its lower (straight) limit
  for (int s : closing) EXPECT_EQ(s, 1);
  const Eigen::VectorXd g = CalcExtendedPosture(*gripper_, &closing);
  EXPECT_DOUBLE_EQ(g[0], 0.045);  // jaws fully open
  EXPECT_DOUBLE_EQ(g[1], 0.045);
  EXPECT_EQ(closing, std::vector<int>({-1, -1}));
}

TEST_F(PowerGraspTest, CylindricalPowerGraspThreeFingerHand) {
  const FunctionalMapping mapping = MapVirtualFingers(*hand_->hand(), PowerConfig());
  const MappedGrasp g =
      CalcPowerGrasp(*hand_cm_, mapping, cylinder_->object, MakeCue(0, DegToRad(15), 0.015));
  ExpectValidPowerGrasp(*hand_cm_, *cylinder_, g, 4);
  // Every finger wraps: at least one contact on each, the primary opposing the secondaries.
  std::set<int> fingers;
  for (const RobotContact& c : g.contacts)
    if (c.finger >= 0) fingers.insert(c.finger);
  EXPECT_EQ(fingers, std::set<int>({0, 1, 2}));
  // The palm ends under the cylinder, its normal turned towards the axis by at most the start's
  // lateral offset (4 mm at 33 mm: 6.9°).
  EXPECT_GT(PivotZ(*hand_, g).z(), std::cos(std::atan(0.004 / 0.033)));
}

// The approach and adjustment do not know the table, so a grasp that leaves a link under it is
// infeasible with the reason; a table 1 cm under every link leaves it feasible, the hand where it was.
TEST_F(PowerGraspTest, ALinkUnderTheTableMakesTheGraspInfeasible) {
  const FunctionalMapping mapping = MapVirtualFingers(*hand_->hand(), PowerConfig());
  const PowerGraspCue cue = MakeCue(0, DegToRad(15), 0.015);
  const MappedGrasp free = CalcPowerGrasp(*hand_cm_, mapping, cylinder_->object, cue);
  ASSERT_TRUE(free.feasible) << free.reason;
  double lowest = std::numeric_limits<double>::infinity();
  for (const LinkCollisionShapes& l : hand_cm_->Pose(free.X_WB, free.q).links) lowest = std::min(lowest, CalcLinkSupportGap(l, 0.0));
  PowerGraspObject on_table = cylinder_->object;
  on_table.support_z = lowest - 0.01;
  const MappedGrasp same = CalcPowerGrasp(*hand_cm_, mapping, on_table, cue);
  EXPECT_TRUE(same.feasible) << same.reason;
  EXPECT_TRUE(same.X_WB.isApprox(free.X_WB, 1e-12));  // the wrapping's steps differ, not the hand pose
  PowerGraspObject cut = cylinder_->object;
  cut.support_z = lowest + 0.01;
  const MappedGrasp under = CalcPowerGrasp(*hand_cm_, mapping, cut, cue);
  EXPECT_FALSE(under.feasible);
  EXPECT_THAT(under.reason, ::testing::HasSubstr("under the table"));
}

TEST_F(PowerGraspTest, CylindricalPowerGraspGripper) {
  const FunctionalMapping mapping = MapVirtualFingers(*gripper_->hand(), PowerConfig());
  const MappedGrasp g =
      CalcPowerGrasp(*gripper_cm_, mapping, cylinder_->object, MakeCue(0, DegToRad(10), 0.01));
  ExpectValidPowerGrasp(*gripper_cm_, *cylinder_, g, 2);
  // Jaws closed onto the sides, each touching (gap 0.25–0.5 mm): q_a + q_b = 2 × (33 + 6) mm + gaps.
  EXPECT_GE(g.q[0] + g.q[1], 0.078 + 0.0005 - 0.0001);  // the 64-gon's faces are 0.04 mm inside r
  EXPECT_LE(g.q[0] + g.q[1], 0.078 + 0.001 + 1e-6);
}

TEST_F(PowerGraspTest, PowerGraspOnABox) {
  // A 50 × 120 × 40 mm box (x × y × z) above the palm, resting on its footprint at z = 0.
  auto box = MakeObject(MakeBox(0.05, 0.12, 0.04), Eigen::Isometry3d(Eigen::Translation3d(0.003, 0, 0)));
  PowerGraspCue cue = MakeCue(0, DegToRad(8), 0.012);
  cue.X_WH_grasp.translation().z() += 0.033;  // the box's bottom face is at z = 0
  cue.X_WH_before.translation().z() += 0.033;
  const FunctionalMapping mapping = MapVirtualFingers(*hand_->hand(), PowerConfig());
  const MappedGrasp g = CalcPowerGrasp(*hand_cm_, mapping, box->object, cue);
  ExpectValidPowerGrasp(*hand_cm_, *box, g, 3);
  const FunctionalMapping gm = MapVirtualFingers(*gripper_->hand(), PowerConfig());
  const MappedGrasp gg = CalcPowerGrasp(*gripper_cm_, gm, box->object, cue);
  ExpectValidPowerGrasp(*gripper_cm_, *box, gg, 2);
  EXPECT_GE(gg.q[0] + gg.q[1], 0.05 + 0.012);  // jaws on the 50 mm faces, within the contact tolerance
  EXPECT_LE(gg.q[0] + gg.q[1], 0.05 + 0.012 + 2 * 0.002);
  EXPECT_GT(PivotZ(*gripper_, gg).z(), std::cos(DegToRad(3)));  // palm flat on the bottom face
  EXPECT_GT(PivotZ(*hand_, g).z(), std::cos(DegToRad(3)));
}

TEST_F(PowerGraspTest, AlignmentFollowsTheHumanApproach) {
  // Rotating about the cylinder's axis leaves the grasp's fit unchanged, so the palm normal stays on
  // the human approach direction (±25°), whatever the robot placement's initial tilt.
  const FunctionalMapping mapping = MapVirtualFingers(*hand_->hand(), PowerConfig());
  for (double tilt : {DegToRad(25), DegToRad(-25)}) {
    const MappedGrasp g =
        CalcPowerGrasp(*hand_cm_, mapping, cylinder_->object, MakeCue(tilt, DegToRad(20), 0.015, 0.0));
    EXPECT_TRUE(g.feasible) << g.reason;
    const Eigen::Vector3d approach(std::sin(tilt), 0, std::cos(tilt));
    EXPECT_GT(PivotZ(*hand_, g).dot(approach), std::cos(DegToRad(2))) << RadToDeg(tilt);
  }
}

TEST_F(PowerGraspTest, RepulsionEscapesAnInitialCollision) {
  // The robot palm starts 6 mm inside the cylinder.
  const FunctionalMapping mapping = MapVirtualFingers(*hand_->hand(), PowerConfig());
  const MappedGrasp g = CalcPowerGrasp(*hand_cm_, mapping, cylinder_->object, MakeCue(0, 0, -0.006));
  ExpectValidPowerGrasp(*hand_cm_, *cylinder_, g, 4);
}

TEST_F(PowerGraspTest, AlignmentRepelsOutOfCollision) {
  // The palm starts flush, 5 mm under the cylinder; the human approached tilted 40° about x, so
  // turning the palm onto it about the pivot sweeps its ±30 mm edges up into the cylinder, and each
  // step is repelled out of it.
  const FunctionalMapping mapping = MapVirtualFingers(*hand_->hand(), PowerConfig());
  PowerGraspCue cue;
  cue.X_WH_grasp = Eigen::Translation3d(0, 0, -0.033 - 0.005 - kPalmHalfZ);
  cue.X_WH_before = cue.X_WH_grasp;
  cue.X_WH_before.translation() -=
      0.02 * (Eigen::AngleAxisd(DegToRad(40), Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ());
  const MappedGrasp g = CalcPowerGrasp(*hand_cm_, mapping, cylinder_->object, cue);
  ExpectValidPowerGrasp(*hand_cm_, *cylinder_, g, 4);
  // Without repulsion the turn ends in the cylinder.
  PowerGraspParams no_repulsion;
  no_repulsion.max_repulsion_steps = 0;
  const MappedGrasp stuck = CalcPowerGrasp(*hand_cm_, mapping, cylinder_->object, cue, no_repulsion);
  EXPECT_FALSE(stuck.feasible);
  EXPECT_EQ(stuck.reason.rfind(
                "no collision-free approach alignment: link 'palm' still penetrates the object at ", 0),
            0u)
      << stuck.reason;
}

TEST_F(PowerGraspTest, Deterministic) {
  const FunctionalMapping mapping = MapVirtualFingers(*hand_->hand(), PowerConfig());
  const PowerGraspCue cue = MakeCue(DegToRad(10), DegToRad(12), 0.02);
  const MappedGrasp a = CalcPowerGrasp(*hand_cm_, mapping, cylinder_->object, cue);
  const MappedGrasp b = CalcPowerGrasp(*hand_cm_, mapping, cylinder_->object, cue);
  EXPECT_TRUE(a.X_WB.isApprox(b.X_WB, 0.0));
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.contacts.size(), b.contacts.size());
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST_F(PowerGraspTest, UnusedFingersStayExtended) {
  // {(0)(1)(2)}: the middle finger plays no VF and stays straight.
  VirtualFingerConfiguration c;
  c.vfs = {{{0}, 1.0}, {{1}, 1.0}, {{2}, 1.0}};
  const FunctionalMapping mapping = MapVirtualFingers(*hand_->hand(), c);
  ASSERT_EQ(mapping.unused_fingers, std::vector<int>({2}));
  const MappedGrasp g = CalcPowerGrasp(*hand_cm_, mapping, cylinder_->object, MakeCue(0, 0, 0.01));
  for (int pos : hand_->hand()->fingers[2].positions) EXPECT_EQ(g.q[pos], 0.0);
  EXPECT_TRUE(g.feasible) << g.reason;
}

TEST_F(PowerGraspTest, InfeasibleCases) {
  const FunctionalMapping mapping = MapVirtualFingers(*gripper_->hand(), PowerConfig());
  // Out of reach: the hand 0.5 m below the cylinder.
  const MappedGrasp far = CalcPowerGrasp(*gripper_cm_, mapping, cylinder_->object, MakeCue(0, 0, 0.5));
  EXPECT_FALSE(far.feasible);
  EXPECT_EQ(far.reason, "palm never reached the object within 300 mm of approach");
  // Too big for the open gripper (jaws' inner faces 78 mm apart): a 100 mm wide box.
  auto big = MakeObject(MakeBox(0.1, 0.06, 0.05), Eigen::Isometry3d::Identity());
  PowerGraspCue cue = MakeCue(0, 0, 0.02);
  cue.X_WH_grasp.translation().z() += 0.033 - 0.07;  // start below the box's footprint
  cue.X_WH_before.translation().z() += 0.033 - 0.07;
  const MappedGrasp too_big = CalcPowerGrasp(*gripper_cm_, mapping, big->object, cue);
  EXPECT_FALSE(too_big.feasible);
  EXPECT_EQ(too_big.reason.rfind("finger link 'jaw_", 0), 0u) << too_big.reason;
  EXPECT_NE(too_big.reason.find("touched the object before the palm"), std::string::npos);
  // The result is never silently partial: the pose and posture are where the planner stopped.
  EXPECT_TRUE(gripper_->WithinLimits(too_big.q));
  EXPECT_TRUE(too_big.contacts.empty());
}

TEST_F(PowerGraspTest, BadParams) {
  const FunctionalMapping mapping = MapVirtualFingers(*hand_->hand(), PowerConfig());
  PowerGraspParams p;
  p.step = -1;
  try {
    CalcPowerGrasp(*hand_cm_, mapping, cylinder_->object, MakeCue(0, 0, 0.01), p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "power grasp: step: expected a finite value > 0, got -1");
  }
  PowerGraspParams q;
  q.max_adjustment_steps = -1;
  try {
    CalcPowerGrasp(*hand_cm_, mapping, cylinder_->object, MakeCue(0, 0, 0.01), q);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "power grasp: max_adjustment_steps: expected a count >= 0, got -1");
  }
  PowerGraspObject none;
  EXPECT_THROW(CalcPowerGrasp(*hand_cm_, mapping, none, MakeCue(0, 0, 0.01)), InputError);
}

}  // namespace
}  // namespace pbd
