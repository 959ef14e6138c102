#include "io/rig_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "io/gray_image_io.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;

RigFile MakeRigFile() {
  RigFile f;
  f.rig = MakeVergedRig({0, 0, 1}, {1, 0, 0}, {0, 0.2}, {0.1, 2, 1}, CameraIntrinsics{800, 801, 320, 240}, 640, 480);
  RigCalibrationInfo k;
  k.views = 5;
  k.rms_error_px = 0.03;
  k.max_error_px = 0.1;
  k.camera_rms_error_px = {0.02, 0.04};
  f.calibration = k;
  return f;
}

TEST(RigJsonTest, RoundTrips) {
  const RigFile f = MakeRigFile();
  const std::string text = WriteRigJson(f);
  const RigFile back = ParseRigJson(text, "rig.json");
  ASSERT_EQ(back.rig.cameras.size(), 2u);
  EXPECT_EQ(back.rig.cameras[1].name, "camera2");
  EXPECT_EQ(back.rig.cameras[0].intrinsics.fy, 801);
  EXPECT_TRUE(back.rig.cameras[1].X_WC.isApprox(f.rig.cameras[1].X_WC, 1e-12));
  ASSERT_TRUE(back.calibration.has_value());
  EXPECT_EQ(back.calibration->views, 5);
  EXPECT_EQ(back.calibration->camera_rms_error_px, (std::vector<double>{0.02, 0.04}));
  // (Poses pass through quaternions: a re-write may differ in the last digit, never more.)
  EXPECT_TRUE(ParseRigJson(WriteRigJson(back), "again.json").rig.cameras[1].X_WC.isApprox(f.rig.cameras[1].X_WC, 1e-12));
}

TEST(RigJsonTest, BadFilesAreClearErrors) {
  const std::string text = WriteRigJson(MakeRigFile());
  const auto expect = [&](const std::string& from, const std::string& to, const std::string& message) {
    std::string t = text;
    const std::size_t at = t.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    try {
      ParseRigJson(t, "rig.json");
      ADD_FAILURE() << "expected InputError for " << to;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
  };
  expect("\"version\": 1", "\"version\": 2", "field 'version'");
  expect("\"fx\": 800", "\"fx\": 0", "intrinsics: expected finite values with fx, fy > 0");
  expect("\"name\": \"camera2\"", "\"name\": \"camera1\"", "expected unique camera names");
  expect("\"width\": 640", "\"width\": 640, \"lens\": 1", "unknown key 'lens'");
  expect("\"height\": 480", "\"height\": \"480\"", "cameras[0].height");
  EXPECT_THROW(ParseRigJson("{\"format\": \"pbd-rig\", \"version\": 1, \"cameras\": [], \"calibration\": null}", "r.json"),
               InputError);
}

TEST(GrayImageIoTest, EightBitPngRoundTrip) {
  GrayImage image;
  image.width = 5;
  image.height = 3;
  for (int i = 0; i < 15; ++i) image.pixels.push_back(i / 14.0f);
  const auto dir = testing::MakeTempDir("gray_image_io");
  SaveGrayImage(image, dir / "a.png");
  const GrayImage back = LoadGrayImage(dir / "a.png");
  ASSERT_EQ(back.width, 5);
  ASSERT_EQ(back.height, 3);
  for (int i = 0; i < 15; ++i) EXPECT_NEAR(back.pixels[static_cast<std::size_t>(i)], image.pixels[static_cast<std::size_t>(i)], 0.5 / 255 + 1e-6);
  EXPECT_THROW(DecodeGrayImage("not an image", "x.png"), InputError);
  EXPECT_THROW(DecodeGrayImage("", "x.png"), InputError);
}

}  // namespace
}  // namespace pbd
