// Synthetic grasps (core/grasp_synthesizer.h) on the real scanned YCB objects, recognised through
// hand contacts -> contact web -> virtual fingers -> classification, as on the primitives. Lives
// with the io tests because it loads meshes (io/mesh_io.h); skipped when ../shared/data is absent.

#include <filesystem>
#include <initializer_list>

#include <gtest/gtest.h>

#include "core/contact_web.h"
#include "core/grasp_synthesizer.h"
#include "core/hand_contacts.h"
#include "core/hand_pose_adjustment.h"
#include "core/units.h"
#include "core/virtual_finger.h"
#include "io/mesh_io.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

// The soup can in its body frame (SOURCE.md / objects.json: p = v + (0.01, -0.084, -0.002)):
// origin at the footprint centre, +z up; radius 3.3 cm — the thesis's thick cylinder (Table 7).
TriangleMesh LoadSoupCan() {
  TriangleMesh can = LoadMesh(testing::SharedDataDir() / "objects/ycb/005_tomato_soup_can/005_tomato_soup_can.obj");
  for (Eigen::Vector3d& v : can.vertices) v += Eigen::Vector3d(0.01, -0.084, -0.002);
  return can;
}

// The gelatin box in its body frame (objects.json: p = R_z(-0.25) v + (0.025, 0.003, 0)): lying
// flat, about 7.2 × 8.8 × 3 cm, axis-aligned, origin at the footprint centre — the data's "small flat
// box (precision / lateral pinch)".
TriangleMesh LoadGelatinBox() {
  TriangleMesh box = LoadMesh(testing::SharedDataDir() / "objects/ycb/009_gelatin_box/009_gelatin_box.obj");
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-0.25, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (Eigen::Vector3d& v : box.vertices) v = R * v + Eigen::Vector3d(0.025, 0.003, 0.0);
  return box;
}

GraspType Recognise(const HandModel& model, const HandJoints& q, const Eigen::Isometry3d& X_WH,
                    const CollisionObject& object, bool* penetrating) {
  const HandContacts c = CalcHandContacts(model, q, X_WH, object, Eigen::Isometry3d::Identity());
  *penetrating = c.penetrating;
  const ContactWeb web = MakeContactWeb(c.contacts);
  return ClassifyGrasp(web, CalcVirtualFingerMapping(web), c.thumb_abduction).label.type;
}

// Each kind's synthetic grasp on `mesh` is recognised with its intended label, without
// interpenetration.
void ExpectRecognised(const HandModel& model, const TriangleMesh& mesh, const CollisionObject& object,
                      std::initializer_list<SyntheticGraspKind> kinds) {
  for (SyntheticGraspKind kind : kinds) {
    const SyntheticGrasp g = MakeSyntheticGrasp(model, kind, mesh);
    bool penetrating = true;
    EXPECT_EQ(Recognise(model, g.q, g.X_WH, object, &penetrating), g.intended.type) << SyntheticGraspKindName(kind);
    EXPECT_FALSE(penetrating) << SyntheticGraspKindName(kind);
  }
}

// The primitives' injected errors (tests/core/hand_pose_adjustment_test.cc) on each kind's grasp:
// the label comes back after the §6.3.1 adjustment every time.
void ExpectRecoveredAfterEveryInjectedError(const HandModel& model, const TriangleMesh& mesh, const CollisionObject& object,
                                            std::initializer_list<SyntheticGraspKind> kinds) {
  for (SyntheticGraspKind kind : kinds) {
    const SyntheticGrasp g = MakeSyntheticGrasp(model, kind, mesh);
    const Eigen::Vector3d p_W_sensor = testing::BackOfHandSensor(g.X_WH);
    int recovered = 0, trials = 0;
    for (const Eigen::Matrix3d& R : testing::InjectedOrientationErrors()) {
      const HandPoseAdjustment a =
          AdjustHandPose(model, g.q, testing::RotateAboutPoint(g.X_WH, R, p_W_sensor), p_W_sensor, object, g.X_WO);
      ++trials;
      EXPECT_TRUE(a.found || a.penetration_after < a.penetration_before) << SyntheticGraspKindName(kind);
      bool penetrating = true;
      if (Recognise(model, g.q, a.X_WH, object, &penetrating) == g.intended.type) ++recovered;
      if (a.found) {
        EXPECT_FALSE(penetrating) << SyntheticGraspKindName(kind) << " error " << trials;
      }
    }
    EXPECT_EQ(recovered, trials) << SyntheticGraspKindName(kind);
  }
}

TEST(GraspYcbTest, SoupCanGraspsAreRecognisedAsOnThePrimitiveCylinder) {
  PBD_REQUIRE_SHARED_DATA("objects/ycb/005_tomato_soup_can/005_tomato_soup_can.obj");
  const TriangleMesh can = LoadSoupCan();
  const MeshBounds b = CalcMeshBounds(can);
  ASSERT_NEAR(0.5 * b.size().x(), 0.033, 0.002);  // the thesis's 3.3 cm radius
  const HandModel model = HandModel::Make({});
  const CollisionObject object = CollisionObject::Make(can, "005_tomato_soup_can.obj");
  // The kinds the can fits: those of the 3.3 cm cylinder.
  ExpectRecognised(model, can, object, {SyntheticGraspKind::kCylindricalPower, SyntheticGraspKind::kCoalHammerType2});
}

TEST(GraspYcbTest, SoupCanAdjustmentUndoesInjectedErrors) {
  PBD_REQUIRE_SHARED_DATA("objects/ycb/005_tomato_soup_can/005_tomato_soup_can.obj");
  const TriangleMesh can = LoadSoupCan();
  const HandModel model = HandModel::Make({});
  const CollisionObject object = CollisionObject::Make(can, "005_tomato_soup_can.obj");
  ExpectRecoveredAfterEveryInjectedError(model, can, object,
                                         {SyntheticGraspKind::kCylindricalPower, SyntheticGraspKind::kCoalHammerType2});
}

// The five-fingered prismatic grasp on the gelatin box's long edges (the fingers on one 3 cm face,
// the thumb on the opposite one, 7.4 cm apart; the synthetic plate's layout, core/grasp_synthesizer.h)
// and the lateral pinch: recognised as on the primitives; the prismatic grasp's label also comes back
// after each of the primitives' injected errors (the lateral pinch's after 6 of 8: in the other two
// the adjusted thumb leaves the box; docs/grasp-recognition.md "Synthetic grasps").
TEST(GraspYcbTest, GelatinBoxFingertipAndLateralPinchGrasps) {
  PBD_REQUIRE_SHARED_DATA("objects/ycb/009_gelatin_box/009_gelatin_box.obj");
  const TriangleMesh box = LoadGelatinBox();
  const MeshBounds b = CalcMeshBounds(box);
  ASSERT_NEAR(b.size().z(), 0.030, 0.002);  // the scan: 3.0 cm thick (the collision box 2.8)
  const HandModel model = HandModel::Make({});
  const CollisionObject object = CollisionObject::Make(box, "009_gelatin_box.obj");
  ExpectRecognised(model, box, object, {SyntheticGraspKind::kPrismaticPrecision, SyntheticGraspKind::kLateralPinch});
  const SyntheticGrasp g = MakeSyntheticGrasp(model, SyntheticGraspKind::kPrismaticPrecision, box);
  const HandContacts c = CalcHandContacts(model, g.q, g.X_WH, object, g.X_WO);
  EXPECT_EQ(MakeContactWeb(c.contacts).contact_code, "111110");
  EXPECT_EQ(c.contacts.size(), 5u);  // N0 = N1 = 5
  ExpectRecoveredAfterEveryInjectedError(model, box, object, {SyntheticGraspKind::kPrismaticPrecision});
}

}  // namespace
}  // namespace pbd
