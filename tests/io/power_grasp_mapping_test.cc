// Kang §7.7, Fig. 76: the cylindrical power grasp {(0)(1)(2345)} mapped onto the bundled
// Utah/MIT-layout hand, Salisbury-layout hand and parallel-jaw gripper (assets/robots, through
// LoadRobot) on assets/objects/cylinder_r33mm.obj: feasible, no interpenetration (FCL exact
// tests), every contact within 2 mm of the surface, joint limits held, Ferrari–Canny ε > 0.
#include <cmath>
#include <memory>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "core/functional_mapping.h"
#include "core/power_grasp.h"
#include "core/units.h"
#include "io/mesh_io.h"
#include "io/robot_description.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

struct Cylinder {
  TriangleMesh mesh;
  std::unique_ptr<CollisionObject> collision;
  std::vector<OrientedPoint> points;
  PowerGraspObject object;
};

// The 33 mm cylinder (O: axis z, z ∈ [0, h]) lying along W y, its axis through the W origin.
std::unique_ptr<Cylinder> LoadCylinder() {
  auto c = std::make_unique<Cylinder>();
  c->mesh = LoadMesh(testing::AssetDir() / "objects" / "cylinder_r33mm.obj");
  c->collision = std::make_unique<CollisionObject>(CollisionObject::Make(c->mesh, "cylinder_r33mm.obj"));
  SurfaceSamplingParams sp;
  sp.spacing = 0.0025;  // Kang §7.6: 1–3 mm
  c->points = CalcOrientedSurfacePoints(c->mesh, sp);
  const double h = CalcMeshBounds(c->mesh).max.z();
  c->object.collision = c->collision.get();
  c->object.points = &c->points;
  c->object.X_WO =
      Eigen::Translation3d(0, -0.5 * h, 0) * Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX());
  return c;
}

// The human cue: the hand approached along `approach` (tilted by `tilt` about the cylinder's axis,
// W y) towards the axis and stopped 15 mm short; the robot hand, placed by a fixed X_HB relative to
// an arbitrary human hand frame, starts with its pivot on that line, turned 8° about x off it (the
// alignment turns it back), its y along the cylinder's axis.
PowerGraspCue MakeCue(const RobotModel& model, double tilt) {
  const Eigen::Vector3d approach(std::sin(tilt), 0, std::cos(tilt));
  const Eigen::VectorXd q = CalcExtendedPosture(model);
  const Eigen::Isometry3d X_BP = model.CalcLinkPoses(q)[model.hand()->pivot_link] * model.hand()->X_LP;
  const Eigen::Isometry3d X_WP = Eigen::Translation3d(-(0.033 + 0.015) * approach) *
                                 Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(DegToRad(8), Eigen::Vector3d::UnitX());
  const Eigen::Isometry3d X_WB = X_WP * X_BP.inverse();
  const Eigen::Isometry3d X_BH(Eigen::Translation3d(0.02, 0.01, -0.05) *
                               Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  PowerGraspCue cue;
  cue.X_WH_grasp = X_WB * X_BH;
  cue.X_HB = X_BH.inverse();
  cue.X_WH_before = cue.X_WH_grasp;
  cue.X_WH_before.translation() -= 0.02 * approach;  // 2 cm over the last k = 2 frames
  return cue;
}

void CheckFig76(const std::string& robot_file, double tilt, int min_touching_fingers) {
  SCOPED_TRACE(robot_file + " approach tilted " + std::to_string(RadToDeg(tilt)) + " deg");
  const RobotModel model = LoadRobot(testing::AssetDir() / "robots" / robot_file);
  const RobotCollisionModel cm = RobotCollisionModel::Make(model);
  const std::unique_ptr<Cylinder> cyl = LoadCylinder();
  VirtualFingerConfiguration config;
  config.vfs = {{{0}, 1.0}, {{1}, 1.0}, {{2, 3, 4, 5}, 0.8}};
  const FunctionalMapping mapping = MapVirtualFingers(*model.hand(), config);
  const MappedGrasp g = CalcPowerGrasp(cm, mapping, cyl->object, MakeCue(model, tilt));
  ASSERT_TRUE(g.feasible) << g.reason;
  EXPECT_TRUE(model.WithinLimits(g.q));
  EXPECT_LE(g.max_penetration, 1e-5);
  EXPECT_GT(g.quality.epsilon, 0);
  // No interpenetration by FCL's exact tests of every link shape against the mesh.
  const Eigen::Isometry3d X_OW = cyl->object.X_WO.inverse();
  for (const LinkCollisionShapes& l : cm.Pose(g.X_WB, g.q).links) {
    for (const FingerSegment& s : l.segments)
      EXPECT_FALSE(
          cyl->collision->CheckCapsuleCollision(X_OW * s.p_A, X_OW * s.p_B, std::max(s.radius_a, s.radius_b)))
          << model.links()[l.link].name;
    for (const ConvexPolyhedron& p : l.polyhedra) {
      std::vector<Eigen::Vector3d> v;
      for (const Eigen::Vector3d& x : p.vertices) v.push_back(X_OW * x);
      EXPECT_FALSE(cyl->collision->CheckConvexCollision(v)) << model.links()[l.link].name;
    }
  }
  EXPECT_TRUE(FindFingerCollisions(cm.Pose(g.X_WB, g.q)).empty());
  // The palm normal stays near the human approach (rotating about the cylinder's axis is a symmetry,
  // so only the adjustment's rocking on the contact line moves it).
  const Eigen::Isometry3d X_WP =
      model.CalcLinkPoses(g.q, g.X_WB)[model.hand()->pivot_link] * model.hand()->X_LP;
  EXPECT_GT(X_WP.linear().col(2).dot(Eigen::Vector3d(std::sin(tilt), 0, std::cos(tilt))),
            std::cos(DegToRad(5)));
  std::set<int> fingers;
  for (const RobotContact& c : g.contacts) {
    EXPECT_LE(c.gap, 0.002);
    EXPECT_GE(c.gap, -1e-5);
    EXPECT_LT(std::abs(cyl->collision->CalcPointDistance(X_OW * c.p_WC).distance), 1e-4);
    if (c.finger >= 0) fingers.insert(c.finger);
  }
  EXPECT_GE(static_cast<int>(fingers.size()), min_touching_fingers);
}

// Utah/MIT layout: the thumb opposes the middle finger in one plane, so the middle finger stops on
// the thumb (the §7.6 finger–finger check) and thumb, index and ring touch.
TEST(PowerGraspMappingTest, Fig76UtahMitHand) {
  for (double tilt : {0.0, 15.0, -15.0}) CheckFig76("utah_mit_hand.robot.json", DegToRad(tilt), 3);
}
// Salisbury layout: its small palm never reaches the cylinder; the object is cradled by the open
// fingers' bases and all three fingers wrap.
TEST(PowerGraspMappingTest, Fig76SalisburyHand) {
  for (double tilt : {0.0, 15.0, -15.0}) CheckFig76("salisbury_hand.robot.json", DegToRad(tilt), 3);
}
TEST(PowerGraspMappingTest, Fig76ParallelJawGripper) {
  for (double tilt : {0.0, 15.0, -15.0}) CheckFig76("parallel_jaw_gripper.robot.json", DegToRad(tilt), 2);
}

}  // namespace
}  // namespace pbd
