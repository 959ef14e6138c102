// Issue 9's last acceptance line: "the Chapter 8 demonstration tracked from stereo-recovered range
// images instead of simulated ones stays within 1 cm". The peg insertion of
// tests/core/object_tracking_test.cc (Kang §6.5.2, Chapter 8), its range image at every frame now
// recovered by multibaseline stereo (vision/stereo_depth.h) from the four cameras' active-light
// images (vision/active_light.h) instead of SimulateRangeImage.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/peg_insertion_scene.h"
#include "vision/active_light.h"
#include "vision/stereo_depth.h"

namespace pbd {
namespace {

TEST(StereoTrackingTest, Chapter8PegInsertionFromStereoRangeImagesStaysWithin1cm) {
  testing::PegInsertionScene s = testing::MakePegInsertionScene(11);
  ASSERT_EQ(s.subtask.object_id, "peg_1");
  const Eigen::Isometry3d& X_WR = s.stationary[1].X_WO;

  // A tabletop-scale Version 2 rig: four 320 × 240 cameras on a 0.4 m bar, 0.9 m in front of the
  // receptacle and 0.5 m above it, verged on it; the projector above the bar's centre.
  const Eigen::Vector3d target = X_WR.translation() + Eigen::Vector3d(0, 0, 0.04);
  const CameraRig rig = MakeVergedRig(target + Eigen::Vector3d(-0.2, -0.9, 0.5), {1, 0, 0}, {0.0, 0.1, 0.24, 0.4}, target,
                                      CameraIntrinsics{500, 500, 159.5, 119.5}, 320, 240);
  ActiveProjector projector;
  projector.intrinsics = {500, 500, 511.5, 383.5};  // the pattern ~9 px per period in these images
  projector.X_WP = MakeLookAtPose(target + Eigen::Vector3d(0, -0.9, 0.65), target);
  ActiveImageParams images_params;
  images_params.supersampling = 1;
  StereoDepthParams stereo;
  stereo.z_min = 0.7;
  stereo.z_max = 1.5;
  stereo.planes = 128;
  stereo.window = 5;  // the peg is ~12 px wide: a 9 px window's border fattening cost 6 mm, 5 px: 3.4 mm
  std::vector<RangeImage> images;
  for (std::size_t j = 0; j < s.truth.size(); ++j) {
    s.scene.SetPose(s.peg_id, s.truth[j]);
    images_params.seed = static_cast<std::uint32_t>(s.subtask.grasp_frame + static_cast<int>(j));
    images.push_back(RecoverStereoDepth(rig, RenderActiveStereoImages(s.scene, rig, projector, images_params), stereo));
  }
  const TrackingResult r = TrackObject(s.peg, s.motion.X_WO, s.subtask.grasp_frame, images, s.stationary);
  ASSERT_EQ(r.frames.size(), s.truth.size());
  double worst = 0, worst_tracker = 0;
  for (size_t j = 0; j < s.truth.size(); ++j) {
    const double e = testing::PegError(r.frames[j].X_WO, s.truth[j]);
    worst = std::max(worst, e);
    worst_tracker = std::max(worst_tracker, testing::PegError(s.motion.X_WO[j], s.truth[j]));
    EXPECT_LT(e, 0.01) << "frame " << r.frames[j].frame;
    EXPECT_TRUE(r.frames[j].refined) << "frame " << r.frames[j].frame;
  }
  RecordProperty("worst_error_mm", std::to_string(1e3 * worst));
  std::printf("[ report   ] peg tracking from stereo: %zu frames, worst error %.2f mm (tracker alone %.2f mm)\n", s.truth.size(),
              1e3 * worst, 1e3 * worst_tracker);
}

}  // namespace
}  // namespace pbd
