// Calibrating the Version 2 rig (Kang Appendix C.2) from rendered images of the 7 × 7 dot grid at
// five positions between 1.5 and 3.5 m (the thesis: "at various depth positions (five in our
// case)"), tilted so that the focal lengths are observable: the recovered rig against the rendered
// one (issue 9: focal lengths within 0.5 %, camera centres within 2 mm, reprojection < 0.3 px).
#include "vision/calibration.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;

CameraRig MakeCalibrationRig() {
  const CameraIntrinsics K{800, 790, 322.0, 236.5};
  CameraRig rig = MakeVergedRig({0, 0, 1.0}, {1, 0, 0}, {0.0, 0.15, 0.35, 0.6}, {0.3, 2.5, 1.0}, K, 640, 480);
  rig.cameras[2].intrinsics = {810, 805, 318.0, 241.0};  // the cameras differ
  return rig;
}

// The board centred on the line of sight through the fixation point at distance `along`, turned
// by `tilt_x` and `tilt_y` (rad) about its own axes; it faces the cameras (B's z away from them).
Eigen::Isometry3d BoardPose(const DotGrid& grid, double along, double tilt_x, double tilt_y) {
  const Eigen::Vector3d centre(0.3, along, 1.0);
  Eigen::Matrix3d R;  // B: x along W's x, y down (−W z), z away from the cameras (+W y)
  R.col(0) = Eigen::Vector3d::UnitX();
  R.col(1) = -Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitY();
  R = R * Eigen::AngleAxisd(tilt_x, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(tilt_y, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d half((grid.cols - 1) * grid.spacing / 2, (grid.rows - 1) * grid.spacing / 2, 0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = centre - R * half;
  return X;
}

std::vector<std::vector<GrayImage>> RenderViews(const CameraRig& rig, const DotGrid& grid) {
  const double d = M_PI / 180;
  const std::vector<std::array<double, 3>> poses = {
      {1.5, 20 * d, -15 * d}, {2.0, -25 * d, 10 * d}, {2.5, 15 * d, 25 * d}, {3.0, -20 * d, -20 * d}, {3.5, 25 * d, 15 * d}};
  std::vector<std::vector<GrayImage>> views;
  CalibrationImageParams params;
  params.supersampling = 2;  // anti-aliased enough for the blob centres (and 2.25× fewer rays than 3)
  for (std::size_t i = 0; i < poses.size(); ++i) {
    params.seed = static_cast<std::uint32_t>(i + 1);
    views.push_back(RenderCalibrationImages(rig, grid, BoardPose(grid, poses[i][0], poses[i][1], poses[i][2]), params));
  }
  return views;
}

std::vector<std::string> Names(const CameraRig& rig) {
  std::vector<std::string> names;
  for (const RigCamera& c : rig.cameras) names.push_back(c.name);
  return names;
}

TEST(DotGridTest, FindsEveryDotInTheBoardsOrder) {
  const CameraRig rig = MakeCalibrationRig();
  const DotGrid grid;
  const Eigen::Isometry3d X_WB = BoardPose(grid, 2.2, 0.3, -0.2);
  const std::vector<GrayImage> images = RenderCalibrationImages(rig, grid, X_WB);
  const std::vector<Eigen::Vector3d> points = DotGridPoints(grid);
  ASSERT_EQ(points.size(), 49u);
  for (std::size_t c = 0; c < rig.cameras.size(); ++c) {
    const auto dots = DetectDotGrid(images[c], grid);
    ASSERT_TRUE(dots.has_value()) << rig.cameras[c].name;
    double worst = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d uvz = ProjectToCamera(rig.cameras[c], X_WB * points[i]);
      worst = std::max(worst, ((*dots)[i] - uvz.head<2>()).norm());
    }
    // The blob centre of a dot seen obliquely is its ellipse's, a little off the projected centre.
    EXPECT_LT(worst, 0.5) << rig.cameras[c].name;
  }
  GrayImage blank = images[0];
  std::fill(blank.pixels.begin(), blank.pixels.end(), 0.5f);
  EXPECT_FALSE(DetectDotGrid(blank, grid).has_value());
}

TEST(CalibrationTest, RecoversTheRenderedRig) {
  const CameraRig truth = MakeCalibrationRig();
  const DotGrid grid;
  const RigCalibration cal = CalibrateRig(RenderViews(truth, grid), Names(truth), grid);
  double focal = 0, centre = 0;
  EXPECT_EQ(cal.views, 5);
  RecordProperty("rms_reprojection_px", std::to_string(cal.rms_error));
  EXPECT_LT(cal.rms_error, 0.3);
  ASSERT_EQ(cal.rig.cameras.size(), 4u);
  EXPECT_TRUE(cal.rig.cameras[0].X_WC.isApprox(Eigen::Isometry3d::Identity()));
  const Eigen::Isometry3d X_C0W = truth.cameras[0].X_WC.inverse();
  for (std::size_t c = 0; c < 4; ++c) {
    const CameraIntrinsics& k = cal.rig.cameras[c].intrinsics;
    const CameraIntrinsics& t = truth.cameras[c].intrinsics;
    focal = std::max({focal, std::abs(k.fx / t.fx - 1), std::abs(k.fy / t.fy - 1)});
    EXPECT_NEAR(k.fx / t.fx, 1.0, 0.005) << truth.cameras[c].name;
    EXPECT_NEAR(k.fy / t.fy, 1.0, 0.005) << truth.cameras[c].name;
    EXPECT_NEAR(k.cx, t.cx, 3.0) << truth.cameras[c].name;
    EXPECT_NEAR(k.cy, t.cy, 3.0) << truth.cameras[c].name;
    // Camera centres in the reference camera's frame (the rig's origin, §C.2).
    const Eigen::Vector3d centre_true = X_C0W * truth.cameras[c].X_WC.translation();
    centre = std::max(centre, (cal.rig.cameras[c].X_WC.translation() - centre_true).norm());
    EXPECT_LT((cal.rig.cameras[c].X_WC.translation() - centre_true).norm(), 0.002) << truth.cameras[c].name;
    const Eigen::Matrix3d R_true = X_C0W.linear() * truth.cameras[c].X_WC.linear();
    EXPECT_LT(Eigen::AngleAxisd(R_true.transpose() * cal.rig.cameras[c].X_WC.linear()).angle(), 0.002);
  }
  RecordProperty("max_focal_error_percent", std::to_string(100 * focal));
  RecordProperty("max_centre_error_mm", std::to_string(1000 * centre));
}

TEST(CalibrationTest, TooFewViewsOrDotsNotFoundAreClearErrors) {
  const CameraRig truth = MakeCalibrationRig();
  const DotGrid grid;
  std::vector<std::vector<GrayImage>> views = RenderViews(truth, grid);
  const std::vector<std::string> names = Names(truth);
  try {
    CalibrateRig({views[0], views[1]}, names, grid);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected the dot grid in at least 3 positions (the thesis used five), got 2"));
  }
  // Camera 3 sees a blank board in three of the five views.
  for (int v : {0, 2, 4}) std::fill(views[v][2].pixels.begin(), views[v][2].pixels.end(), 0.5f);
  try {
    CalibrateRig(views, names, grid);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("camera 'camera3': the dot grid found in 2 of 5 views, need ≥ 3"));
  }
  std::vector<std::vector<GrayImage>> missing = views;
  missing[1].pop_back();
  EXPECT_THROW(CalibrateRig(missing, names, grid), InputError);
  std::vector<std::vector<GrayImage>> sizes = views;
  sizes[3][1].width = 320;
  sizes[3][1].pixels.resize(320 * 480);
  try {
    CalibrateRig(sizes, names, grid);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("camera 'camera2': view 4: expected the image size of its first view"));
  }
}

}  // namespace
}  // namespace pbd
