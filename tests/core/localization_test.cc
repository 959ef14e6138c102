#include "core/localization.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/primitive_shapes.h"
#include "core/range_simulation.h"
#include "core/units.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

RangeCamera WorkspaceCamera(int w, int h) {
  RangeCamera cam;
  cam.width = w;
  cam.height = h;
  const double f = 1.1 * w;  // about a 50° horizontal field
  cam.intrinsics = {f, f, (w - 1) / 2.0, (h - 1) / 2.0};
  cam.X_WC = MakeLookAtPose(Eigen::Vector3d(-0.2, 0.0, 0.75), Eigen::Vector3d(0.45, 0.0, 0.0));
  return cam;
}

double AngleDeg(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return RadToDeg(Eigen::AngleAxisd(A.transpose() * B).angle());
}

TEST(LocalizationTest, RecoversBoxPoseFromNoisyRangeImage) {
  const TriangleMesh box = MakeBox(0.08, 0.05, 0.04);
  const TriangleMesh cyl = MakeCylinder(0.033, 0.075);
  RayCastScene scene;
  scene.AddObject(MakeBox(1.5, 1.5, 0.02), testing::PoseAboutZ(0, 0.4, 0, -0.02), "table");
  const Eigen::Isometry3d X_WB = testing::PoseAboutZ(DegToRad(25), 0.42, -0.05, 0);
  scene.AddObject(box, X_WB, "box");
  scene.AddObject(cyl, testing::PoseAboutZ(0, 0.5, 0.12, 0), "cylinder");  // a distractor
  const RangeImage img = SimulateRangeImage(scene, WorkspaceCamera(320, 240), MakeLightStripeModel(3));
  // Initial guess 2 cm and 15° off.
  const Eigen::Isometry3d init = testing::PoseAboutZ(DegToRad(10), 0.435, -0.035, 0);
  const LocalizationResult r = LocalizeObjectInRangeImage(box, img, init);
  EXPECT_LT((r.X_WO.translation() - X_WB.translation()).norm(), 0.002);
  EXPECT_LT(AngleDeg(r.X_WO.linear(), X_WB.linear()), 1.0);
  EXPECT_LT(r.rms, 0.001);
  EXPECT_GT(r.inlier_fraction, 0.5);
  EXPECT_EQ(r.start_scores.size(), 4u);  // three orthogonal starts and the 180° pass
  EXPECT_GE(r.points, 100);
}

TEST(LocalizationTest, FlipPassResolvesUpsideDownStart) {
  // Kang Appendix A.2: a peg started upside down (anti-parallel axis) is recovered by the 180° pass.
  const TriangleMesh peg = MakePeg();
  RayCastScene scene;
  scene.AddObject(MakeBox(1.5, 1.5, 0.02), testing::PoseAboutZ(0, 0.4, 0, -0.02), "table");
  const Eigen::Isometry3d X_WP = testing::PoseAboutZ(0, 0.45, 0.0, 0);
  scene.AddObject(peg, X_WP, "peg");
  const RangeImage img = SimulateRangeImage(scene, WorkspaceCamera(320, 240), MakeIdealRangeModel());
  Eigen::Isometry3d init = X_WP;
  init.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  init.translation() = Eigen::Vector3d(0.455, 0.005, 0.09);  // upside down: the tip at the top
  LocalizationParams p;
  p.orthogonal_starts = false;
  const LocalizationResult r = LocalizeObjectInRangeImage(peg, img, init, p);
  EXPECT_TRUE(r.flipped);
  EXPECT_LT((r.X_WO.translation() - X_WP.translation()).norm(), 0.002);
  EXPECT_LT(RadToDeg(std::acos(std::min(1.0, r.X_WO.linear().col(2).dot(Eigen::Vector3d::UnitZ())))), 1.0);
  p.check_flip = false;
  const LocalizationResult no_flip = LocalizeObjectInRangeImage(peg, img, init, p);
  EXPECT_FALSE(no_flip.flipped);
  EXPECT_GT(no_flip.score, r.score);
}

TEST(LocalizationTest, InitialPositionFromElevationChange) {
  // Kang §6.3.1 Pass 1: before/after elevation maps; the removed region's centroid is within a
  // couple of cm of the object (its visible top), good enough to start the refinement.
  const TriangleMesh cyl = MakeCylinder(0.033, 0.075);
  RayCastScene scene;
  scene.AddObject(MakeBox(1.5, 1.5, 0.02), testing::PoseAboutZ(0, 0.4, 0, -0.02), "table");
  const int obj = scene.AddObject(cyl, testing::PoseAboutZ(0, 0.40, -0.08, 0), "cylinder");
  const RangeCamera cam = WorkspaceCamera(320, 240);
  const RangeImage before = SimulateRangeImage(scene, cam, MakeLightStripeModel(1));
  scene.SetPose(obj, testing::PoseAboutZ(0, 0.40, 0.12, 0));
  const RangeImage after = SimulateRangeImage(scene, cam, MakeLightStripeModel(2));
  const Eigen::Vector2d lo(0.2, -0.3), hi(0.7, 0.3);
  const ElevationChange c =
      CalcElevationChange(CalcElevationMap(before, lo, hi, 0.005), CalcElevationMap(after, lo, hi, 0.005), 0.01);
  EXPECT_GT(c.removed_cells, 50);
  EXPECT_GT(c.added_cells, 50);
  EXPECT_LT((c.p_W_removed.head<2>() - Eigen::Vector2d(0.40, -0.08)).norm(), 0.02);
  EXPECT_LT((c.p_W_added.head<2>() - Eigen::Vector2d(0.40, 0.12)).norm(), 0.02);
  const Eigen::Isometry3d init = MakeInitialPose(cyl, c.p_W_removed);
  const LocalizationResult r = LocalizeObjectInRangeImage(cyl, before, init);
  EXPECT_LT((r.X_WO.translation() - Eigen::Vector3d(0.40, -0.08, 0)).norm(), 0.002);
  EXPECT_LT(RadToDeg(std::acos(std::min(1.0, r.X_WO.linear().col(2).z()))), 1.0);
}

TEST(LocalizationTest, BadInputThrows) {
  const TriangleMesh box = MakeBox(0.08, 0.05, 0.04);
  RangeImage img;
  img.width = 4;
  img.height = 3;
  img.depth.assign(11, 1.0f);
  try {
    LocalizeObjectInRangeImage(box, img, testing::PoseAboutZ(0, 0, 0, 0));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "localization: range image: depth: expected 12 pixels (4x3), got 11");
  }
  img.depth.assign(12, std::nanf(""));
  try {
    LocalizeObjectInRangeImage(box, img, testing::PoseAboutZ(0, 0, 0, 0));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "localization: range image: all pixels invalid (or masked)");
  }
  try {
    LocalizeObject(box, {Eigen::Vector3d(5, 5, 5)}, testing::PoseAboutZ(0, 0, 0, 0));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "localization: 0 range points near the initial position; expected at least 10");
  }
  LocalizationParams p;
  p.max_steps.pop_back();
  EXPECT_THROW(LocalizeObject(box, {}, testing::PoseAboutZ(0, 0, 0, 0), p), InputError);
}

}  // namespace
}  // namespace pbd
