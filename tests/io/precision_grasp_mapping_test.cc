// Kang §7.8 on the bundled hands (assets/robots): the fingertip precision grasp of Fig. 78 (thumb
// against index + middle on a block) for the Utah/MIT and Salisbury layouts and the gripper, the Chapter 8
// grasps of §8.5 — the peg's five-fingered prismatic grasp (Fig. 89) and the receptacle's
// four-fingered disc grasp (Fig. 88) — for both hands and the gripper, and Fig. 78 on the third-party hands.
#include <cmath>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/functional_mapping.h"
#include "core/precision_grasp.h"
#include "core/primitive_shapes.h"
#include "core/robot_collision.h"
#include "core/units.h"
#include "io/robot_description.h"
#include "tests/core/contact_support.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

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

Scene MakeScene(TriangleMesh mesh, const Eigen::Isometry3d& X_WO) {
  SurfaceSamplingParams sampling;
  sampling.spacing = 0.0025;
  std::vector<OrientedPoint> points = CalcOrientedSurfacePoints(mesh, sampling);
  CollisionObject object = CollisionObject::Make(mesh, "object");
  return Scene{std::move(mesh), std::move(object), std::move(points), X_WO};
}

FunctionalMapping MapGrasp(const RobotModel& hand, const std::vector<std::vector<int>>& vfs) {
  VirtualFingerConfiguration config;
  for (const std::vector<int>& fingers : vfs) {
    VirtualFinger vf;
    vf.fingers = fingers;
    vf.cohesive_index = fingers.size() == 1 ? 1.0 : 0.9;
    config.vfs.push_back(vf);
  }
  return MapVirtualFingers(*hand.hand(), config);
}

// The acceptance checks: feasible, every fingertip within 2 mm of the surface, joint limits held,
// no link penetrating the object (the §7.6 collision model; the resting fingertips ≤ 0.5 mm).
void ExpectAcceptableGrasp(const RobotModel& hand, const Scene& scene, const PrecisionGraspResult& r,
                           std::size_t contacts) {
  const MappedGrasp& g = r.grasp;
  ASSERT_TRUE(g.feasible) << g.reason;
  ASSERT_EQ(g.contacts.size(), contacts);
  EXPECT_TRUE(hand.WithinLimits(g.q));
  const Eigen::Isometry3d X_OW = scene.X_WO.inverse();
  const std::vector<Eigen::Isometry3d> X_WL = hand.CalcLinkPoses(g.q, g.X_WB);
  std::vector<int> tips;
  for (const RobotContact& c : g.contacts) {
    const RobotFinger& f = hand.hand()->fingers[static_cast<std::size_t>(c.finger)];
    tips.push_back(f.tip_link);
    const double gap =
        scene.object.CalcPointDistance(X_OW * (X_WL[static_cast<std::size_t>(f.tip_link)] * f.p_LT)).distance -
        f.tip_radius;
    EXPECT_LE(std::abs(gap), 0.002) << f.name;
  }
  const RobotCollisionModel collision = RobotCollisionModel::Make(hand);
  const PosedRobotHand posed = collision.Pose(g.X_WB, g.q);
  for (std::size_t link = 0; link < hand.links().size(); ++link) {
    const LinkCollisionShapes& shapes = posed.links[link];
    if (shapes.segments.empty() && shapes.polyhedra.empty()) continue;
    const LinkObjectProximity p = CalcLinkObjectProximity(shapes, scene.object, scene.X_WO);
    const bool tip = std::find(tips.begin(), tips.end(), static_cast<int>(link)) != tips.end();
    EXPECT_GE(p.distance, tip ? -0.0005 : 0.0) << hand.links()[link].name;
    if (!tip) {
      EXPECT_FALSE(p.penetrating) << hand.links()[link].name;
    }
  }
  EXPECT_TRUE(FindFingerCollisions(posed).empty());
  EXPECT_GE(r.compatibility, r.initial_compatibility);
  EXPECT_GT(g.quality.compatibility, 0.0);
  EXPECT_TRUE(g.quality.force_closure);
  EXPECT_GT(g.quality.epsilon, 0.0);
}

// Fig. 78: a 6 × 3 × 6 cm block held by the thumb (−y face) against index and middle (+y face),
// 4 cm up (the Kang §5.6.1 Example 1 layout, assets/grasps/example1_prismatic_three_finger.json).
// The robot fingertips (Ø 2–2.2 cm) are spread wider than the human ones (2 cm apart).
std::vector<ContactPoint> BlockPinch(const Scene& s) {
  const Eigen::Matrix3d R = s.X_WO.linear();
  return {HumanTip(1, s.X_WO * Eigen::Vector3d(0, -0.015, 0.04), R * Eigen::Vector3d(0, -1, 0)),
          HumanTip(2, s.X_WO * Eigen::Vector3d(-0.01, 0.015, 0.04), R * Eigen::Vector3d(0, 1, 0)),
          HumanTip(3, s.X_WO * Eigen::Vector3d(0.01, 0.015, 0.04), R * Eigen::Vector3d(0, 1, 0))};
}

Eigen::Isometry3d ObjectPose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.5, 0.1, 0.02);
  X.linear() = Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

// Fig. 78 on a bundled hand: the block pinch {(1)(23)} of the block at ObjectPose.
struct BlockPinchCase {
  RobotModel hand;
  Scene scene;
  PrecisionGraspResult result;
  std::size_t contact_fingers = 0;
};

BlockPinchCase MapBlockPinch(const std::string& robot_file) {
  BlockPinchCase c{LoadRobot(testing::AssetDir() / "robots" / robot_file), MakeScene(MakeBox(0.06, 0.03, 0.06), ObjectPose()),
                   {}, 0};
  const FunctionalMapping mapping = MapGrasp(c.hand, {{1}, {2, 3}});
  c.result = CalcPrecisionGrasp(c.hand, mapping, BlockPinch(c.scene), c.scene.object, c.scene.points, c.scene.X_WO,
                                Eigen::Vector3d(0, 0, 0.03));
  std::set<int> fingers;
  for (const VirtualFingerAssignment& a : mapping.assignments) fingers.insert(a.robot_fingers.begin(), a.robot_fingers.end());
  c.contact_fingers = fingers.size();
  return c;
}

TEST(PrecisionGraspMappingTest, UtahMitFingertipPrecisionGraspOfABlock) {
  const BlockPinchCase c = MapBlockPinch("utah_mit_hand.robot.json");
  EXPECT_EQ(c.contact_fingers, 3u);
  ExpectAcceptableGrasp(c.hand, c.scene, c.result, c.contact_fingers);
}

TEST(PrecisionGraspMappingTest, SalisburyFingertipPrecisionGraspOfABlock) {
  const BlockPinchCase c = MapBlockPinch("salisbury_hand.robot.json");
  ExpectAcceptableGrasp(c.hand, c.scene, c.result, 3);
}

TEST(PrecisionGraspMappingTest, ParallelJawGripperFingertipPrecisionGraspOfABlock) {
  // The gripper plays the thumb with one jaw and index + middle with the other: an antipodal pair
  // across the block's 3 cm (soft-finger contacts give ε > 0).
  const BlockPinchCase c = MapBlockPinch("parallel_jaw_gripper.robot.json");
  ExpectAcceptableGrasp(c.hand, c.scene, c.result, 2);
  ASSERT_EQ(c.result.grasp.contacts.size(), 2u);
  EXPECT_LT(c.result.grasp.contacts[0].n_W.dot(c.result.grasp.contacts[1].n_W), -0.96);  // within 15° of opposite
}

// Fig. 89: the peg (Ø 2.5 cm, 9 cm) upright, the thumb on one side, the four fingers spread along
// its axis on the other (the hand approaches from the side): the five-fingered prismatic grasp
// {(1)(2345)} of §8.5.
std::vector<ContactPoint> PegPrismatic(const Scene& s) {
  const double r = 0.0125;
  const Eigen::Matrix3d R = s.X_WO.linear();
  std::vector<ContactPoint> human = {HumanTip(1, s.X_WO * Eigen::Vector3d(-r, 0, 0.045), R * Eigen::Vector3d(-1, 0, 0))};
  for (int f = 2; f <= 5; ++f) {
    const double a = 0.15 * (f - 3.5);
    const Eigen::Vector3d n(std::cos(a), std::sin(a), 0);
    human.push_back(HumanTip(f, s.X_WO * (Eigen::Vector3d(0, 0, 0.075 - 0.018 * (f - 2)) + r * n), R * n));
  }
  return human;
}

// Fig. 88: the receptacle (Ø 8 cm, 4 cm tall) from above, the four-fingered disc grasp of §8.5 —
// thumb, index, middle and ring fingertips round its rim 1 cm below the top, {(1)(2)(34)} (the
// printout's {(0)(1)(23)} in 0-based fingers); the little finger off the object.
std::vector<ContactPoint> ReceptacleDisc(const Scene& s) {
  const double r = 0.04, z = 0.03;
  const Eigen::Matrix3d R = s.X_WO.linear();
  const double angles[4] = {kPi, DegToRad(55), 0.0, DegToRad(-55)};  // thumb, index, middle, ring
  std::vector<ContactPoint> human;
  for (int f = 1; f <= 4; ++f) {
    const double a = angles[f - 1];
    const Eigen::Vector3d n(std::cos(a), std::sin(a), 0);
    human.push_back(HumanTip(f, s.X_WO * (Eigen::Vector3d(0, 0, z) + r * n), R * n));
  }
  return human;
}

PrecisionGraspResult MapChapter8(const RobotModel& hand, const Scene& scene, const std::vector<ContactPoint>& human,
                                 const std::vector<std::vector<int>>& vfs, const Eigen::Vector3d& p_O_centre) {
  return CalcPrecisionGrasp(hand, MapGrasp(hand, vfs), human, scene.object, scene.points, scene.X_WO, p_O_centre);
}

std::size_t ContactFingers(const RobotModel& hand, const std::vector<std::vector<int>>& vfs) {
  const FunctionalMapping mapping = MapGrasp(hand, vfs);
  std::set<int> fingers;
  for (const VirtualFingerAssignment& a : mapping.assignments) fingers.insert(a.robot_fingers.begin(), a.robot_fingers.end());
  return fingers.size();
}

class Chapter8MappingTest : public ::testing::TestWithParam<const char*> {};

TEST_P(Chapter8MappingTest, PegFiveFingeredPrismatic) {
  const RobotModel hand = LoadRobot(testing::AssetDir() / "robots" / (std::string(GetParam()) + ".robot.json"));
  const Scene scene = MakeScene(MakePeg(), ObjectPose());
  const std::vector<std::vector<int>> vfs = {{1}, {2, 3, 4, 5}};
  const PrecisionGraspResult r = MapChapter8(hand, scene, PegPrismatic(scene), vfs, Eigen::Vector3d(0, 0, 0.045));
  ExpectAcceptableGrasp(hand, scene, r, ContactFingers(hand, vfs));
}

TEST_P(Chapter8MappingTest, ReceptacleFourFingeredDisc) {
  const RobotModel hand = LoadRobot(testing::AssetDir() / "robots" / (std::string(GetParam()) + ".robot.json"));
  const Scene scene = MakeScene(MakeReceptacle(), ObjectPose());
  const std::vector<std::vector<int>> vfs = {{1}, {2}, {3, 4}};
  const PrecisionGraspResult r = MapChapter8(hand, scene, ReceptacleDisc(scene), vfs, Eigen::Vector3d(0, 0, 0.02));
  ExpectAcceptableGrasp(hand, scene, r, ContactFingers(hand, vfs));
}

INSTANTIATE_TEST_SUITE_P(BundledHands, Chapter8MappingTest,
                         ::testing::Values("utah_mit_hand", "salisbury_hand", "parallel_jaw_gripper"));

// The third-party hands and grippers of ../shared/data/robots (their declarations in
// assets/robots/third_party) on the Fig. 78 fingertip precision grasp of the block: thumb against
// index + middle ({(1)(23)}; a two-fingered gripper plays it with its two jaws). The Barrett hand
// maps it with every acceptance check; the others do not yet, and say why in one line (the notes:
// the Allegro's index and middle meet, the D'Claw's, Franka's and Robotiq's links and the Shadow
// thumb's distal pass into the block — their declared tip points and radii vs their pad shapes).
struct ThirdPartyHand {
  const char* robot_file;
  const char* shared;  // what PBD_REQUIRE_SHARED_DATA checks
  const char* reason;  // nullptr: maps; else what the infeasible result says
};

class ThirdPartyPrecisionMappingTest : public ::testing::TestWithParam<ThirdPartyHand> {};

TEST_P(ThirdPartyPrecisionMappingTest, MapsTheFig78BlockPinch) {
  PBD_REQUIRE_SHARED_DATA(GetParam().shared);
  RobotLoadOptions options;
  options.shared_data_dir = testing::SharedDataDir();
  const RobotModel hand = LoadRobot(testing::AssetDir() / "robots" / "third_party" / GetParam().robot_file, options);
  const Scene scene = MakeScene(MakeBox(0.06, 0.03, 0.06), ObjectPose());
  const std::vector<std::vector<int>> vfs = {{1}, {2, 3}};
  const PrecisionGraspResult r = CalcPrecisionGrasp(hand, MapGrasp(hand, vfs), BlockPinch(scene), scene.object,
                                                    scene.points, scene.X_WO, Eigen::Vector3d(0, 0, 0.03));
  if (GetParam().reason == nullptr) {
    ExpectAcceptableGrasp(hand, scene, r, ContactFingers(hand, vfs));
  } else {
    EXPECT_FALSE(r.grasp.feasible);
    EXPECT_THAT(r.grasp.reason, ::testing::HasSubstr(GetParam().reason));
    EXPECT_EQ(r.grasp.reason.find('\n'), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    SharedHands, ThirdPartyPrecisionMappingTest,
    ::testing::Values(
        ThirdPartyHand{"allegro_right.robot.json", "robots/allegro_hand/right_hand.xml", "of two fingers collide"},
        ThirdPartyHand{"barrett.robot.json", "robots/barrett_hand/bhand_model.urdf", nullptr},
        ThirdPartyHand{"dclaw.robot.json", "robots/dclaw_gripper/dclaw_gripper.urdf", "penetrates the object"},
        ThirdPartyHand{"franka_hand.robot.json", "robots/franka_hand/hand.xml", "penetrates the object"},
        ThirdPartyHand{"robotiq_2f85.robot.json", "robots/robotiq_2f85/2f85.xml", "penetrates the object"},
        ThirdPartyHand{"shadow_right.robot.json", "robots/shadow_hand/right_hand.xml", "penetrates the object"}),
    [](const ::testing::TestParamInfo<ThirdPartyHand>& info) {
      std::string name = info.param.robot_file;
      return name.substr(0, name.find('.'));
    });

}  // namespace
}  // namespace pbd
