// Appendix C.4's rectification of a pair of the verged rig's cameras: after it, the images of one
// scene point lie on the same row (the epipolar lines are the scanlines), and the images follow.
#include "vision/rectification.h"

#include <cmath>
#include <tuple>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace pbd {
namespace {

TEST(RectificationTest, EpipolarLinesBecomeScanlines) {
  const CameraRig rig = MakeVergedRig({0, 0, 1.0}, {1, 0, 0}, {0.0, 0.15, 0.35, 0.6}, {0.3, 2.5, 1.0},
                                      CameraIntrinsics{800, 800, 319.5, 239.5}, 640, 480);
  const RigCamera& a = rig.cameras[0];
  const RigCamera& b = rig.cameras[3];  // the widest pair: 0.6 m, 13.7° of vergence
  // A bright square around one scene point in both images, where that point projects.
  const Eigen::Vector3d p_W(0.45, 2.2, 1.15);
  const Eigen::Vector3d ua = ProjectToCamera(a, p_W), ub = ProjectToCamera(b, p_W);
  const auto image_with_spot = [](const RigCamera& c, const Eigen::Vector3d& uv) {
    GrayImage im;
    im.width = c.width;
    im.height = c.height;
    im.pixels.assign(static_cast<std::size_t>(c.width * c.height), 0.0f);
    for (int v = static_cast<int>(uv.y()) - 3; v <= static_cast<int>(uv.y()) + 3; ++v) {
      for (int u = static_cast<int>(uv.x()) - 3; u <= static_cast<int>(uv.x()) + 3; ++u) {
        im.pixels[static_cast<std::size_t>(v * c.width + u)] = 1.0f;
      }
    }
    return im;
  };
  const RectifiedPair r = RectifyPair(a, image_with_spot(a, ua), b, image_with_spot(b, ub));
  EXPECT_NEAR(r.baseline, 0.6, 1e-12);
  // Scene points anywhere: the same rectified row in both cameras.
  for (const Eigen::Vector3d& q : {p_W, Eigen::Vector3d(0.0, 1.8, 0.7), Eigen::Vector3d(0.7, 3.3, 1.4)}) {
    const Eigen::Vector3d xa = r.H_first * Eigen::Vector3d(ProjectToCamera(a, q).x(), ProjectToCamera(a, q).y(), 1);
    const Eigen::Vector3d xb = r.H_second * Eigen::Vector3d(ProjectToCamera(b, q).x(), ProjectToCamera(b, q).y(), 1);
    EXPECT_NEAR(xa.y() / xa.z(), xb.y() / xb.z(), 1e-6);
    EXPECT_GT(xa.x() / xa.z(), xb.x() / xb.z());  // positive disparity: the scene is in front
  }
  // The spot lands where H says, in both resampled images.
  for (const auto& [image, H, uv] : {std::tuple{&r.first, r.H_first, ua}, std::tuple{&r.second, r.H_second, ub}}) {
    const Eigen::Vector3d x = H * Eigen::Vector3d(uv.x(), uv.y(), 1);
    EXPECT_GT(image->at(static_cast<int>(std::lround(x.x() / x.z())), static_cast<int>(std::lround(x.y() / x.z()))), 0.5f);
  }
  GrayImage wrong;
  wrong.width = 10;
  wrong.height = 10;
  wrong.pixels.assign(100, 0.0f);
  EXPECT_THROW(RectifyPair(a, wrong, b, wrong), InputError);
  EXPECT_THROW(RectifyPair(a, r.first, a, r.first), InputError);
}

}  // namespace
}  // namespace pbd
