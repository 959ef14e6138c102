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
  // The kinds the can fits: those of the 3.3 cm cylinder.
  for (SyntheticGraspKind kind : {SyntheticGraspKind::kCylindricalPower, SyntheticGraspKind::kCoalHammerType2}) {
    const SyntheticGrasp g = MakeSyntheticGrasp(model, kind, can);
    bool penetrating = true;
    EXPECT_EQ(Recognise(model, g.q, g.X_WH, object, &penetrating), g.intended.type) << SyntheticGraspKindName(kind);
    EXPECT_FALSE(penetrating) << SyntheticGraspKindName(kind);
  }
}

TEST(GraspYcbTest, SoupCanAdjustmentUndoesInjectedErrors) {
  PBD_REQUIRE_SHARED_DATA("objects/ycb/005_tomato_soup_can/005_tomato_soup_can.obj");
  const TriangleMesh can = LoadSoupCan();
  const HandModel model = HandModel::Make({});
  const CollisionObject object = CollisionObject::Make(can, "005_tomato_soup_can.obj");
  // The primitives' injected errors (tests/core/hand_pose_adjustment_test.cc).
  for (SyntheticGraspKind kind : {SyntheticGraspKind::kCylindricalPower, SyntheticGraspKind::kCoalHammerType2}) {
    const SyntheticGrasp g = MakeSyntheticGrasp(model, kind, can);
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

}  // namespace
}  // namespace pbd
