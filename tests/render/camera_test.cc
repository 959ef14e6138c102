#include "render/camera.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/units.h"

namespace pbd::render {
namespace {

TEST(CameraTest, TargetProjectsToTheImageCentre) {
  Camera camera;
  camera.p_WE = Eigen::Vector3d(0.3, -1.0, 0.6);
  camera.p_WT = Eigen::Vector3d(0.1, 0.2, 0.05);
  Eigen::Vector2d px;
  ASSERT_TRUE(ProjectToPixel(camera, 640, 480, camera.p_WT, &px));
  EXPECT_NEAR(px.x(), 320.0, 1e-9);
  EXPECT_NEAR(px.y(), 240.0, 1e-9);
  EXPECT_FALSE(ProjectToPixel(camera, 640, 480, camera.p_WE + (camera.p_WE - camera.p_WT), &px));  // behind
}

TEST(CameraTest, FrontPresetLooksAlongPlusYWithXRightAndZUp) {
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-0.5, -0.5, 0), Eigen::Vector3d(0.5, 0.5, 1));
  const Camera camera = MakeFramingCamera(box, CameraPreset::kFront, 4.0 / 3.0);
  EXPECT_NEAR(camera.p_WE.x(), 0.0, 1e-12);
  EXPECT_LT(camera.p_WE.y(), -1.0);
  // Bounding-sphere radius sqrt(3)/2 · 1.1, fitted to the 40° vertical field: d = r / sin(20°).
  EXPECT_NEAR((camera.p_WE - camera.p_WT).norm(), std::sqrt(3.0) / 2 * 1.1 / std::sin(DegToRad(20)), 1e-9);
  Eigen::Vector2d right, up;
  ASSERT_TRUE(ProjectToPixel(camera, 640, 480, camera.p_WT + Eigen::Vector3d(0.1, 0, 0), &right));
  ASSERT_TRUE(ProjectToPixel(camera, 640, 480, camera.p_WT + Eigen::Vector3d(0, 0, 0.1), &up));
  EXPECT_GT(right.x(), 320.0);
  EXPECT_NEAR(right.y(), 240.0, 1e-9);
  EXPECT_LT(up.y(), 240.0);
  EXPECT_NEAR(up.x(), 320.0, 1e-9);
}

TEST(CameraTest, EveryPresetFramesTheWholeBox) {
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0.2, -0.4, 0), Eigen::Vector3d(0.6, 0.1, 0.3));
  for (CameraPreset preset : {CameraPreset::kFront, CameraPreset::kSide, CameraPreset::kTop, CameraPreset::kIso}) {
    for (double aspect : {0.5, 1.0, 16.0 / 9.0}) {
      const int h = 400, w = static_cast<int>(std::lround(aspect * h));
      const Camera camera = MakeFramingCamera(box, preset, aspect);
      ValidateCamera(camera);
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d corner = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
        Eigen::Vector2d px;
        ASSERT_TRUE(ProjectToPixel(camera, w, h, corner, &px));
        EXPECT_GE(px.x(), 0.0) << CameraPresetName(preset);
        EXPECT_LE(px.x(), w) << CameraPresetName(preset);
        EXPECT_GE(px.y(), 0.0) << CameraPresetName(preset);
        EXPECT_LE(px.y(), h) << CameraPresetName(preset);
      }
    }
  }
}

TEST(CameraTest, ViewProjectionAgreesWithProjectToPixel) {
  Camera camera;
  camera.p_WE = Eigen::Vector3d(0.5, -0.8, 0.7);
  camera.p_WT = Eigen::Vector3d(0, 0, 0.1);
  const Eigen::Vector3d p(0.05, 0.12, 0.2);
  const Eigen::Vector4d clip = CalcViewProjection(camera, 640.0 / 480.0) * p.homogeneous();
  const Eigen::Vector2d ndc = clip.head<2>() / clip.w();
  Eigen::Vector2d px;
  ASSERT_TRUE(ProjectToPixel(camera, 640, 480, p, &px));
  EXPECT_NEAR(px.x(), 0.5 * (ndc.x() + 1) * 640, 1e-9);
  EXPECT_NEAR(px.y(), 0.5 * (1 - ndc.y()) * 480, 1e-9);
  const double depth = clip.z() / clip.w();
  EXPECT_GT(depth, -1.0);
  EXPECT_LT(depth, 1.0);
}

TEST(CameraTest, RejectsInvalidCameras) {
  Camera c;
  c.p_WT = c.p_WE;
  EXPECT_THAT([&] { ValidateCamera(c); },
              ::testing::ThrowsMessage<InputError>(::testing::StrEq("camera: target: expected a point other than the eye, got (0, -1, 0.5)")));
  c = Camera{};
  c.up_W = c.p_WT - c.p_WE;
  EXPECT_THROW(ValidateCamera(c), InputError);
  c = Camera{};
  c.vertical_fov = 0;
  EXPECT_THAT([&] { ValidateCamera(c); },
              ::testing::ThrowsMessage<InputError>(::testing::StrEq("camera: vertical_fov: expected an angle in (0, pi) rad, got 0")));
  c = Camera{};
  c.far = c.near;
  EXPECT_THROW(ValidateCamera(c), InputError);
  EXPECT_THROW(MakeFramingCamera(Eigen::AlignedBox3d(), CameraPreset::kIso, 0.0), InputError);
  EXPECT_THROW(MakeFramingCamera(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(INFINITY)),
                                 CameraPreset::kIso, 1.0),
               InputError);
}

TEST(CameraTest, FramingFromADirectionLooksAlongItWithZUp) {
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0.2, -0.4, 0), Eigen::Vector3d(0.6, 0.1, 0.3));
  // The presets are directions: the same camera either way.
  for (CameraPreset preset : {CameraPreset::kFront, CameraPreset::kSide, CameraPreset::kTop, CameraPreset::kIso}) {
    const Camera a = MakeFramingCamera(box, preset, 4.0 / 3.0, 1.05);
    const Camera b = MakeFramingCameraFrom(box, 3.0 * CalcPresetDirection(preset), 4.0 / 3.0, 1.05);
    EXPECT_LT((a.p_WE - b.p_WE).norm(), 1e-12) << CameraPresetName(preset);
    EXPECT_EQ(a.up_W, b.up_W) << CameraPresetName(preset);
  }
  EXPECT_NEAR(CalcPresetDirection(CameraPreset::kIso).norm(), 1.0, 1e-12);
  // Turned 90° about z from the side preset: from +y, z up, the box's centre in the middle.
  const Camera c = MakeFramingCameraFrom(box, Eigen::Vector3d(0, 2, 0), 1.0);
  const Eigen::Vector3d back = (c.p_WE - c.p_WT).normalized();
  EXPECT_LT((back - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_EQ(c.up_W, Eigen::Vector3d::UnitZ());
  EXPECT_LT((c.p_WT - box.center()).norm(), 1e-12);
  // Straight down (within 0.1° of −z): y up.
  EXPECT_EQ(MakeFramingCameraFrom(box, Eigen::Vector3d(1e-5, 0, -1), 1.0).up_W, Eigen::Vector3d::UnitY());
  EXPECT_THAT([&] { MakeFramingCameraFrom(box, Eigen::Vector3d::Zero(), 1.0); },
              ::testing::ThrowsMessage<InputError>(
                  ::testing::StrEq("camera framing: direction: expected a finite non-zero vector, got (0, 0, 0)")));
  EXPECT_THROW(MakeFramingCameraFrom(box, Eigen::Vector3d(std::nan(""), 0, 1), 1.0), InputError);
}

TEST(CameraTest, PresetNamesRoundTrip) {
  for (CameraPreset preset : {CameraPreset::kFront, CameraPreset::kSide, CameraPreset::kTop, CameraPreset::kIso}) {
    EXPECT_EQ(ParseCameraPreset(CameraPresetName(preset)), preset);
  }
  EXPECT_THAT([] { ParseCameraPreset("back"); },
              ::testing::ThrowsMessage<InputError>(::testing::StrEq("camera preset 'back': expected front, side, top or iso")));
}

}  // namespace
}  // namespace pbd::render
