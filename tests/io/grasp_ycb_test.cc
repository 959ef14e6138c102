// Synthetic grasps (core/grasp_synthesizer.h) on the real scanned YCB objects, recognised through
// hand contacts -> contact web -> virtual fingers -> classification, as on the primitives. Lives
// with the io tests because it loads meshes (io/mesh_io.h); skipped when ../shared/data is absent.

#include <filesystem>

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

GraspType Recognise(const HandModel& model, const HandJoints& q, const Eigen::Isometry3d& X_WH,
                    const CollisionObject& object, bool* penetrating) {
  const HandContacts c = CalcHandContacts(model, q, X_WH, object, Eigen::Isometry3d::Identity());
  *penetrating = c.penetrating;
  const ContactWeb web = MakeContactWeb(c.contacts);
  return ClassifyGrasp(web, CalcVirtualFingerMapping(web), c.thumb_abduction).label.type;
}

TEST(GraspYcbTest, SoupCanGraspsAreRecognisedAsOnThePrimitiveCylinder) {
  PBD_REQUIRE_SHARED_DATA("objects/ycb/005_tomato_soup_can/005_tomato_soup_can.obj");
  const TriangleMesh can = LoadSoupCan();
  const MeshBounds b = CalcMeshBounds(can);
  ASSERT_NEAR(0.5 * b.size().x(), 0.033, 0.002);  // the thesis's 3.3 cm radius
  const HandModel model = HandModel::Make({});
  const CollisionObject object = CollisionObject::Make(can, "005_tomato_soup_can.obj");
  // Of the kinds the can fits (the 3.3 cm cylinder's), the type 2 coal-hammer is not recognised on
  // it yet (its C_eff falls on the spherical side of 0.498): docs/grasp-recognition.md.
  for (SyntheticGraspKind kind : {SyntheticGraspKind::kCylindricalPower}) {
    const SyntheticGrasp g = MakeSyntheticGrasp(model, kind, can);
    bool penetrating = true;
    EXPECT_EQ(Recognise(model, g.q, g.X_WH, object, &penetrating), g.intended.type) << SyntheticGraspKindName(kind);
    EXPECT_FALSE(penetrating) << SyntheticGraspKindName(kind);
  }
}

TEST(GraspYcbTest, SoupCanAdjustmentUndoesAnInjectedError) {
  PBD_REQUIRE_SHARED_DATA("objects/ycb/005_tomato_soup_can/005_tomato_soup_can.obj");
  const TriangleMesh can = LoadSoupCan();
  const HandModel model = HandModel::Make({});
  const CollisionObject object = CollisionObject::Make(can, "005_tomato_soup_can.obj");
  const SyntheticGrasp g = MakeSyntheticGrasp(model, SyntheticGraspKind::kCylindricalPower, can);
  const Eigen::Vector3d p_W_sensor = g.X_WH * Eigen::Vector3d(0.06, 0, 0.02);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(DegToRad(8), Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  Eigen::Isometry3d X = g.X_WH;
  X.linear() = R * g.X_WH.linear();
  X.translation() = p_W_sensor + R * (g.X_WH.translation() - p_W_sensor);
  const HandPoseAdjustment a = AdjustHandPose(model, g.q, X, p_W_sensor, object, g.X_WO);
  ASSERT_TRUE(a.found);
  bool penetrating = true;
  EXPECT_EQ(Recognise(model, g.q, a.X_WH, object, &penetrating), GraspType::kCylindricalPower);
  EXPECT_FALSE(penetrating);
}

}  // namespace
}  // namespace pbd
