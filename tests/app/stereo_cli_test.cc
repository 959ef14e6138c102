// `pbd calibrate` and `pbd stereo` end to end (docs/stereo.md, Kang Appendix C): a rendered rig's dot
// grid images and one frame of active-light images as PNG files, calibrated and turned into a range
// image by the command, checked against the rendered truth.
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/primitive_shapes.h"
#include "core/ray_casting.h"
#include "io/gray_image_io.h"
#include "io/range_image_io.h"
#include "io/rig_json.h"
#include "tests/test_support.h"
#include "vision/active_light.h"
#include "vision/calibration.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;

int RunCommand(const std::string& args, const std::filesystem::path& dir, std::string* out) {
  const std::string cmd = std::string("'") + PBD_EXE + "' " + args + " > '" + (dir / "out").string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  *out = testing::ReadFile(dir / "out");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(StereoCliTest, CalibratesAndRecoversDepthFromImageFiles) {
  const auto dir = testing::MakeTempDir("stereo_cli");
  const CameraRig truth = MakeVergedRig({0, 0, 1.0}, {1, 0, 0}, {0.0, 0.15, 0.35, 0.6}, {0.3, 2.5, 1.0},
                                        CameraIntrinsics{800, 800, 319.5, 239.5}, 640, 480);
  // Five tilted positions of the 7 × 7 grid (tests/vision/calibration_test.cc), as PNG files.
  const DotGrid grid;
  const double d = M_PI / 180;
  const std::vector<std::array<double, 3>> poses = {
      {1.5, 20 * d, -15 * d}, {2.0, -25 * d, 10 * d}, {2.5, 15 * d, 25 * d}, {3.0, -20 * d, -20 * d}, {3.5, 25 * d, 15 * d}};
  std::string images;
  CalibrationImageParams cp;
  cp.supersampling = 2;
  for (std::size_t v = 0; v < poses.size(); ++v) {
    Eigen::Matrix3d R;
    R.col(0) = Eigen::Vector3d::UnitX();
    R.col(1) = -Eigen::Vector3d::UnitZ();
    R.col(2) = Eigen::Vector3d::UnitY();
    R = R * Eigen::AngleAxisd(poses[v][1], Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(poses[v][2], Eigen::Vector3d::UnitY());
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.linear() = R;
    X_WB.translation() = Eigen::Vector3d(0.3, poses[v][0], 1.0) - R * Eigen::Vector3d(0.3, 0.3, 0);
    cp.seed = static_cast<std::uint32_t>(v + 1);
    const std::vector<GrayImage> views = RenderCalibrationImages(truth, grid, X_WB, cp);
    for (std::size_t c = 0; c < views.size(); ++c) {
      const std::filesystem::path f = dir / (truth.cameras[c].name + "_" + std::to_string(v + 1) + ".png");
      SaveGrayImage(views[c], f);
      images += " '" + f.string() + "'";
    }
  }
  std::string out;
  ASSERT_EQ(RunCommand("calibrate" + images + " -o '" + (dir / "rig.json").string() + "'", dir, &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("calibrated 4 cameras from 5 views: reprojection RMS "));
  EXPECT_THAT(out, HasSubstr("camera1 (reference)"));
  const RigFile rig = LoadRigFile(dir / "rig.json");
  ASSERT_TRUE(rig.calibration.has_value());
  EXPECT_LT(rig.calibration->rms_error_px, 0.3);
  for (const RigCamera& c : rig.rig.cameras) EXPECT_NEAR(c.intrinsics.fx / 800, 1.0, 0.005) << c.name;

  // One frame of a plane under the sinusoidal projector; depth in the reference camera's frame.
  RayCastScene scene;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(20 * d, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(0.3, 2.0, 0.0);
  scene.AddObject(MakeBox(2.0, 0.02, 2.0), X_WO, "plane");
  ActiveProjector projector;
  projector.X_WP = MakeLookAtPose({0.3, 0.0, 1.25}, {0.3, 2.5, 1.0});
  ActiveImageParams ap;
  ap.supersampling = 1;
  const std::vector<GrayImage> frame = RenderActiveStereoImages(scene, truth, projector, ap);
  std::string frame_files;
  for (std::size_t c = frame.size(); c-- > 0;) {  // named by camera, given out of order
    const std::filesystem::path f = dir / (truth.cameras[c].name + "_frame.png");
    SaveGrayImage(frame[c], f);
    frame_files += " '" + f.string() + "'";
  }
  ASSERT_EQ(RunCommand("stereo '" + (dir / "rig.json").string() + "'" + frame_files + " --planes 128 -o '" + (dir / "range.png").string() + "'",
                dir, &out),
            0)
      << out;
  EXPECT_THAT(out, HasSubstr("depth at "));
  ASSERT_TRUE(std::filesystem::exists(dir / "range.json"));  // -o range.png: the sidecar beside it
  const RangeImage range = LoadRangeImage(dir / "range.png");
  const std::vector<Eigen::Vector3d> points = CalcWorldPoints(range);  // in the reference camera's frame
  ASSERT_GT(points.size(), 200000u);
  const Eigen::Isometry3d X_OC0 = X_WO.inverse() * truth.cameras[0].X_WC;
  double sum = 0;
  for (const Eigen::Vector3d& p : points) sum += std::abs((X_OC0 * p).y() + 0.01);
  // 8-bit images and millimetre depths (the range-image PNG) add to the library's 0.4 mm.
  EXPECT_LT(sum / static_cast<double>(points.size()), 0.003);

  // Bad input: one image too few; an image not named <camera>_<view>.
  EXPECT_EQ(RunCommand("stereo '" + (dir / "rig.json").string() + "' '" + (dir / "camera1_frame.png").string() + "' -o '" +
                    (dir / "x.json").string() + "'",
                dir, &out),
            1);
  EXPECT_THAT(out, HasSubstr("expected one image per camera of"));
  EXPECT_EQ(RunCommand("calibrate '" + (dir / "rig.json").string() + "' -o '" + (dir / "y.json").string() + "'", dir, &out), 1);
  EXPECT_THAT(out, HasSubstr("expected a calibration image named <camera>_<view>.<ext>"));
}

}  // namespace
}  // namespace pbd
