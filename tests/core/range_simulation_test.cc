#include "core/range_simulation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/primitive_shapes.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

// A table top (z ≤ 0) and a box on it, seen from 1 m straight above... nearly (look-at needs a
// non-vertical view, so the camera is 1 mm off to the side).
RangeCamera TopCamera(int w = 160, int h = 120) {
  RangeCamera cam;
  cam.width = w;
  cam.height = h;
  cam.intrinsics = {200, 200, (w - 1) / 2.0, (h - 1) / 2.0};
  cam.X_WC = MakeLookAtPose(Eigen::Vector3d(0.001, 0, 1.0), Eigen::Vector3d(0, 0, 0));
  return cam;
}

TEST(RangeSimulationTest, IdealDepthMatchesGeometryAndBackProjects) {
  RayCastScene scene;
  scene.AddObject(MakeBox(1.0, 1.0, 0.02), testing::TranslationTo(0, 0, -0.02), "table");
  scene.AddObject(MakeBox(0.1, 0.1, 0.1), testing::TranslationTo(0, 0, 0), "box");
  std::vector<int> labels;
  const RangeImage img = SimulateRangeImage(scene, TopCamera(), MakeIdealRangeModel(), &labels);
  ASSERT_EQ(img.size(), 160 * 120);
  EXPECT_EQ(CountValidPixels(img), img.size());
  // Centre pixel: the box top at z = 0.1, 0.9 m from the camera (the view is 0.06° off vertical).
  EXPECT_NEAR(img.at(80, 60), 0.9, 1e-4);
  EXPECT_EQ(labels[60 * 160 + 80], 1);
  EXPECT_NEAR(img.at(2, 2), 1.0, 2e-3);  // the table
  EXPECT_EQ(labels[2 * 160 + 2], 0);
  for (const Eigen::Vector3d& p : CalcWorldPoints(img, 7)) {
    const bool on_box = std::abs(p.x()) < 0.05 - 1e-3 && std::abs(p.y()) < 0.05 - 1e-3;
    const bool off_box = std::abs(p.x()) > 0.05 + 1e-3 || std::abs(p.y()) > 0.05 + 1e-3;
    if (on_box) {
      EXPECT_NEAR(p.z(), 0.1, 1e-4);
    }
    if (off_box) {
      EXPECT_NEAR(p.z(), 0.0, 1e-4);
    }
  }
}

TEST(RangeSimulationTest, NoiseHasTheStatedSigmaAndIsSeeded) {
  RayCastScene scene;
  scene.AddObject(MakeBox(2.0, 2.0, 0.02), testing::TranslationTo(0, 0, -0.02), "table");
  RangeSensorModel m = MakeIdealRangeModel();
  m.noise_constant = 0.001;
  m.noise_quadratic = 0.001;  // σ = 1 mm + 1 mm/m² × (1 m)² = 2 mm
  m.seed = 7;
  const RangeImage ideal = SimulateRangeImage(scene, TopCamera(), MakeIdealRangeModel());
  const RangeImage a = SimulateRangeImage(scene, TopCamera(), m);
  const RangeImage b = SimulateRangeImage(scene, TopCamera(), m);
  EXPECT_EQ(CountValidPixels(ideal), ideal.size());
  EXPECT_EQ(CountValidPixels(a), a.size());
  EXPECT_EQ(a.depth, b.depth);
  double ss = 0, sum = 0;
  for (size_t i = 0; i < a.depth.size(); ++i) {
    const double e = a.depth[i] - ideal.depth[i];
    sum += e;
    ss += e * e;
  }
  const double n = static_cast<double>(a.depth.size());
  EXPECT_NEAR(std::sqrt(ss / n), 0.002, 0.0001);
  EXPECT_NEAR(sum / n, 0.0, 0.0001);
  m.seed = 8;
  EXPECT_NE(SimulateRangeImage(scene, TopCamera(), m).depth, a.depth);
}

TEST(RangeSimulationTest, DropoutAndShadows) {
  RayCastScene scene;
  scene.AddObject(MakeBox(2.0, 2.0, 0.02), testing::TranslationTo(0, 0, -0.02), "table");
  scene.AddObject(MakeBox(0.1, 0.1, 0.3), testing::TranslationTo(0, 0, 0), "tower");
  RangeSensorModel m = MakeIdealRangeModel();
  m.dropout_probability = 0.25;
  const RangeImage drop = SimulateRangeImage(scene, TopCamera(), m);
  EXPECT_NEAR(1.0 - static_cast<double>(CountValidPixels(drop)) / drop.size(), 0.25, 0.02);
  m.dropout_probability = 0;
  m.p_C_secondary = Eigen::Vector3d(0.4, 0, 0);  // projector 40 cm along the image +x
  std::vector<int> labels;
  const RangeImage shadowed = SimulateRangeImage(scene, TopCamera(), m, &labels);
  // The tower (0.3 m tall, 0.7 m from the camera) casts a shadow on the table on the far side
  // from the projector: pixels left of the tower (image −x) are invalid.
  int invalid_left = 0, invalid_right = 0;
  for (int v = 50; v < 70; ++v) {
    for (int u = 0; u < 160; ++u) {
      if (!std::isnan(shadowed.at(u, v))) continue;
      (u < 80 ? invalid_left : invalid_right) += 1;
      EXPECT_EQ(labels[static_cast<size_t>(v * 160 + u)], -1);
    }
  }
  EXPECT_GT(invalid_left, 100);
  EXPECT_EQ(invalid_right, 0);
}

TEST(RangeSimulationTest, BadCameraAndModelThrow) {
  RayCastScene scene;
  RangeCamera cam = TopCamera();
  cam.width = 0;
  try {
    SimulateRangeImage(scene, cam, MakeIdealRangeModel());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "range simulation: camera size: expected 1..16384 pixels each way, got 0x120");
  }
  RangeSensorModel m = MakeIdealRangeModel();
  m.dropout_probability = 1.5;
  EXPECT_THROW(SimulateRangeImage(scene, TopCamera(), m), InputError);
  const RangeImage empty = SimulateRangeImage(scene, TopCamera(), MakeIdealRangeModel());
  EXPECT_EQ(CountValidPixels(empty), 0);  // nothing in the scene: all invalid
}

TEST(RangeImageTest, BackProjectionLookAtAndValidation) {
  const CameraIntrinsics K{500, 400, 100, 50};
  // Pixel (150, 90) at depth 2 m: x = (150 − 100)/500·2 = 0.2, y = (90 − 50)/400·2 = 0.2.
  EXPECT_TRUE(BackProject(K, 150, 90, 2.0).isApprox(Eigen::Vector3d(0.2, 0.2, 2.0), 1e-12));
  const Eigen::Isometry3d X = MakeLookAtPose(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 1));
  EXPECT_TRUE(X.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-12));   // looks along +x
  EXPECT_TRUE(X.linear().col(1).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));  // image down = world down
  EXPECT_THROW(MakeLookAtPose(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 0)), InputError);
  RangeImage img;
  img.width = 3;
  img.height = 2;
  img.depth = {1, 1, 1, 1, -1, 1};
  try {
    ValidateRangeImage(img, "scan");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "scan: depth at pixel (1, 1): expected a finite positive depth or NaN, got -1");
  }
  img.depth.pop_back();
  try {
    ValidateRangeImage(img, "scan");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "scan: depth: expected 6 pixels (3x2), got 5");
  }
}

TEST(RangeImageTest, ElevationChangeOfHandBuiltMaps) {
  ElevationMap before, after;
  before.nx = after.nx = 4;
  before.ny = after.ny = 1;
  before.cell = after.cell = 0.01;
  before.z = {0, 0.05, 0, std::nan("")};
  after.z = {0, 0, 0.03, 0.04};
  const ElevationChange c = CalcElevationChange(before, after, 0.01);
  EXPECT_EQ(c.removed_cells, 1);
  EXPECT_EQ(c.added_cells, 2);  // cell 3 was unseen before: the floor (0) stands in
  EXPECT_TRUE(c.p_W_removed.isApprox(Eigen::Vector3d(0.015, 0.005, 0.05), 1e-12));
  EXPECT_TRUE(c.p_W_added.isApprox(Eigen::Vector3d(0.03, 0.005, 0.035), 1e-12));
  after.nx = 3;
  EXPECT_THROW(CalcElevationChange(before, after, 0.01), InputError);
}

}  // namespace
}  // namespace pbd
