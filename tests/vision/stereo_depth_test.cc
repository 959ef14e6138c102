// Active multibaseline stereo (Kang §3.2, Appendix C.3–C.4) against known truth: a verged
// four-camera rig and a sinusoidal projector render a plane and a cylinder (vision/active_light.h),
// and the recovered depth is fitted as the thesis's [74] did ("the average errors in fitting planes
// and cylinders to stereo range data are less than 1 mm at distances of 1.5-3.5 m").
#include "vision/stereo_depth.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/primitive_shapes.h"
#include "core/ray_casting.h"
#include "vision/active_light.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;

// The Version 2 rig (§3.2, §C.1): four cameras on a 0.6 m bar 1 m above the floor, verged onto a
// point 2.5 m ahead of the bar's centre; uneven baselines (0.15, 0.35, 0.6 m from the reference).
CameraRig MakeStereoRig(int width = 640, int height = 480, double f = 800) {
  const CameraIntrinsics K{f, f, (width - 1) / 2.0, (height - 1) / 2.0};
  return MakeVergedRig({0, 0, 1.0}, {1, 0, 0}, {0.0, 0.15, 0.35, 0.6}, {0.3, 2.5, 1.0}, K, width, height);
}

ActiveProjector MakeProjector() {
  ActiveProjector p;
  p.X_WP = MakeLookAtPose({0.3, 0.0, 1.25}, {0.3, 2.5, 1.0});
  return p;
}

// One ray per pixel (the pattern's period is ~7 px in the images: no aliasing to speak of) — a
// quarter of the default's rays, for the sanitizer runs.
ActiveImageParams FastImages() {
  ActiveImageParams p;
  p.supersampling = 1;
  return p;
}

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = p;
  return X;
}

TEST(CameraRigTest, VergedRigLooksAtTheFixationPoint) {
  const CameraRig rig = MakeStereoRig();
  ASSERT_EQ(rig.cameras.size(), 4u);
  EXPECT_EQ(rig.cameras[0].name, "camera1");
  for (const RigCamera& c : rig.cameras) {
    const Eigen::Vector3d uvz = ProjectToCamera(c, {0.3, 2.5, 1.0});
    EXPECT_NEAR(uvz.x(), c.intrinsics.cx, 1e-9);
    EXPECT_NEAR(uvz.y(), c.intrinsics.cy, 1e-9);
  }
  // §C.4: "The vergence angle is typically less than 25° between the cameras at the extremes."
  EXPECT_NEAR(CalcMaxVergence(rig), 2 * std::atan(0.3 / 2.5), 1e-9);
  EXPECT_LT(CalcMaxVergence(rig), 25.0 * M_PI / 180);
}

TEST(StereoDepthTest, BandPassRemovesTheCamerasOffsetAndScalesWithTheirGain) {
  GrayImage a;
  a.width = 64;
  a.height = 48;
  for (int v = 0; v < a.height; ++v) {
    for (int u = 0; u < a.width; ++u) a.pixels.push_back(static_cast<float>(0.5 + 0.3 * std::sin(u * 0.9) * std::cos(v * 0.4)));
  }
  GrayImage b = a;
  for (float& x : b.pixels) x = 1.1f * x + 0.05f;  // another camera's gain and offset (§C.3)
  const GrayImage fa = BandPassFilter(a, 0.8, 4.0);
  const GrayImage fb = BandPassFilter(b, 0.8, 4.0);
  ASSERT_EQ(fa.pixels.size(), a.pixels.size());
  double peak = 0;
  for (std::size_t i = 0; i < fa.pixels.size(); ++i) {
    EXPECT_NEAR(fb.pixels[i], 1.1 * fa.pixels[i], 1e-5);
    peak = std::max(peak, std::abs(static_cast<double>(fa.pixels[i])));
  }
  EXPECT_GT(peak, 0.1);  // the pattern's frequencies pass
  EXPECT_THROW(BandPassFilter(a, 4.0, 0.8), InputError);
}

// How the recovered depth of the reference camera compares with the truth: per valid pixel whose
// ray meets the scene, the error `error_of` gives for its recovered point (W); and the pixels with
// a depth where there is no surface.
struct DepthCheck {
  double mean_error = 0;   // m, of |error|
  double p99_error = 0;    // m, the 99th percentile of |error|
  int checked = 0;         // valid pixels on a surface
  int on_surface = 0;      // pixels whose ray meets a surface
  int valid_off_surface = 0;
  int off_surface = 0;
  int valid_far_off_surface = 0;  // of those, more than 2 px from any surface pixel (not a border's)
};

template <typename ErrorOf>
DepthCheck CheckDepth(const RayCastScene& scene, const RigCamera& ref, const RangeImage& depth, ErrorOf error_of) {
  DepthCheck c;
  std::vector<double> errors;
  std::vector<char> surface(static_cast<std::size_t>(depth.width * depth.height), 0);
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const Eigen::Vector3d ray((u - ref.intrinsics.cx) / ref.intrinsics.fx, (v - ref.intrinsics.cy) / ref.intrinsics.fy, 1);
      const RayHit hit = scene.CastRay(ref.X_WC.translation(), ref.X_WC.linear() * ray);
      const float z = depth.at(u, v);
      if (!hit.hit()) {
        ++c.off_surface;
        c.valid_off_surface += std::isfinite(z);
        continue;
      }
      surface[static_cast<std::size_t>(v * depth.width + u)] = 1;
      ++c.on_surface;
      if (!std::isfinite(z)) continue;
      errors.push_back(std::abs(error_of(ref.X_WC * (z * ray), hit)));
    }
  }
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      if (surface[static_cast<std::size_t>(v * depth.width + u)] || !std::isfinite(depth.at(u, v))) continue;
      bool near = false;
      for (int dv = -2; dv <= 2; ++dv) {
        for (int du = -2; du <= 2; ++du) {
          const int uu = u + du, vv = v + dv;
          near = near || (uu >= 0 && vv >= 0 && uu < depth.width && vv < depth.height &&
                          surface[static_cast<std::size_t>(vv * depth.width + uu)]);
        }
      }
      c.valid_far_off_surface += !near;
    }
  }
  c.checked = static_cast<int>(errors.size());
  if (errors.empty()) return c;
  for (double e : errors) c.mean_error += e / static_cast<double>(errors.size());
  std::sort(errors.begin(), errors.end());
  c.p99_error = errors[errors.size() * 99 / 100];
  return c;
}

// The plane, 1.8 m ahead and turned 20° about the vertical: the recovered points lie on it to about
// a millimetre, nearly all of it gets a depth, and nothing where there is no surface.
TEST(StereoDepthTest, RecoversARenderedPlane) {
  const CameraRig rig = MakeStereoRig();
  RayCastScene scene;
  const Eigen::Isometry3d X_WO = Pose({0.3, 1.8, 0.0}, 20.0 * M_PI / 180);
  scene.AddObject(MakeBox(2.0, 0.02, 1.6), X_WO, "plane");
  const std::vector<GrayImage> images = RenderActiveStereoImages(scene, rig, MakeProjector(), FastImages());
  StereoDepthParams params;
  params.planes = 160;
  StereoDepthStats stats;
  const RangeImage depth = RecoverStereoDepth(rig, images, params, &stats);
  EXPECT_EQ(depth.width, 640);
  EXPECT_TRUE(depth.X_WC.isApprox(rig.cameras[0].X_WC));
  const Eigen::Isometry3d X_OW = X_WO.inverse();
  const DepthCheck c = CheckDepth(scene, rig.cameras[0], depth, [&](const Eigen::Vector3d& p_W, const RayHit&) {
    return (X_OW * p_W).y() + 0.01;  // the front face is y = −0.01 in O
  });
  RecordProperty("mean_plane_error_mm", std::to_string(c.mean_error * 1000));
  EXPECT_LT(c.mean_error, 0.002) << "mean distance to the true plane; 99 % within " << c.p99_error * 1000 << " mm";
  EXPECT_LT(c.p99_error, 0.005);
  EXPECT_GT(c.checked, 0.85 * c.on_surface) << stats.ambiguous << " ambiguous, " << stats.border_outliers
                                            << " border outliers, " << stats.out_of_view << " out of view";
  // Where there is no surface, no depth — but for the plane's border pixels (≤ 2 px out: the window).
  EXPECT_LT(c.valid_far_off_surface, 0.001 * c.off_surface + 1) << c.valid_off_surface << " of " << c.off_surface;
}

// The cylinder (r = 15 cm) 3 m ahead, near the far end of the thesis's 1.5–3.5 m.
TEST(StereoDepthTest, RecoversARenderedCylinder) {
  const CameraRig rig = MakeStereoRig();
  RayCastScene scene;
  const double r = 0.15;
  scene.AddObject(MakeCylinder(r, 1.2, 128), Pose({0.3, 3.0, 0.4}, 0), "cylinder");
  const std::vector<GrayImage> images = RenderActiveStereoImages(scene, rig, MakeProjector(), FastImages());
  StereoDepthParams params;
  params.planes = 160;
  StereoDepthStats stats;
  const RangeImage depth = RecoverStereoDepth(rig, images, params, &stats);
  const DepthCheck c = CheckDepth(scene, rig.cameras[0], depth, [&](const Eigen::Vector3d& p_W, const RayHit&) {
    return std::hypot(p_W.x() - 0.3, p_W.y() - 3.0) - r;  // radial error (the caps are out of view)
  });
  RecordProperty("mean_cylinder_error_mm", std::to_string(c.mean_error * 1000));
  EXPECT_LT(c.mean_error, 0.003) << "mean radial error over " << c.checked << " points; 99 % within "
                                 << c.p99_error * 1000 << " mm";
  EXPECT_GT(c.checked, 0.7 * c.on_surface) << stats.ambiguous << " ambiguous, " << stats.border_outliers
                                           << " border outliers, " << stats.out_of_view << " out of view";
  EXPECT_LT(c.valid_far_off_surface, 0.001 * c.off_surface + 1) << c.valid_off_surface << " of " << c.off_surface;
}

TEST(StereoDepthTest, BadInputIsAClearError) {
  const CameraRig rig = MakeStereoRig(64, 48, 80);
  GrayImage image;
  image.width = 64;
  image.height = 48;
  image.pixels.assign(64 * 48, 0.5f);
  const std::vector<GrayImage> four(4, image);
  const auto expect = [&](const std::vector<GrayImage>& images, const StereoDepthParams& p, const std::string& message) {
    try {
      RecoverStereoDepth(rig, images, p);
      FAIL() << "expected InputError: " << message;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
  };
  expect({image, image}, {}, "expected one image per camera of the rig (4), got 2");
  std::vector<GrayImage> small = four;
  small[2].width = 32;
  small[2].pixels.resize(32 * 48);
  expect(small, {}, "image of camera 'camera3': expected 64×48 pixels (the rig's), got 32×48");
  std::vector<GrayImage> nan = four;
  nan[1].pixels[7] = std::nanf("");
  expect(nan, {}, "image of camera 'camera2': expected finite intensities");
  StereoDepthParams p;
  p.z_min = 3;
  p.z_max = 2;
  expect(four, p, "depth range: expected 0 < z_min < z_max");
  p = {};
  p.window = 4;
  expect(four, p, "window: expected an odd size 1..31, got 4");
  p = {};
  p.planes = 1;
  expect(four, p, "planes: expected 2..1024, got 1");
  CameraRig one = rig;
  one.cameras.resize(1);
  EXPECT_THROW(RecoverStereoDepth(one, {image}, {}), InputError);
  CameraRig twins = rig;
  twins.cameras[1].name = "camera1";
  EXPECT_THROW(RecoverStereoDepth(twins, four, {}), InputError);
  // An untextured scene (uniform grey) has no match anywhere: every pixel ambiguous, none invalid-by-error.
  StereoDepthStats stats;
  const RangeImage flat = RecoverStereoDepth(rig, four, {}, &stats);
  EXPECT_EQ(CountValidPixels(flat), 0);
}

}  // namespace
}  // namespace pbd
