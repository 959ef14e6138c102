#include "io/range_image_io.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

RangeImage MakeImage(int w, int h) {
  RangeImage img;
  img.width = w;
  img.height = h;
  img.intrinsics = {500.5, 501.25, (w - 1) / 2.0, (h - 1) / 2.0};
  img.X_WC = MakeLookAtPose(Eigen::Vector3d(-0.2, 0.1, 0.8), Eigen::Vector3d(0.4, 0, 0));
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) img.depth.push_back((u + v) % 7 == 0 ? std::nanf("") : 0.5f + 0.0013f * static_cast<float>(u) + 0.0021f * static_cast<float>(v));
  }
  return img;
}

void ExpectSameCamera(const RangeImage& a, const RangeImage& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_DOUBLE_EQ(a.intrinsics.fx, b.intrinsics.fx);
  EXPECT_DOUBLE_EQ(a.intrinsics.cy, b.intrinsics.cy);
  EXPECT_TRUE(a.X_WC.isApprox(b.X_WC, 1e-12));
}

TEST(RangeImageIoTest, PngRoundTripIsMillimetreExact) {
  const auto dir = testing::MakeTempDir("range_png");
  const RangeImage img = MakeImage(40, 30);
  SaveRangeImage(img, dir / "scan.json");
  EXPECT_TRUE(std::filesystem::exists(dir / "scan.png"));
  const RangeImage back = LoadRangeImage(dir / "scan.png");  // the depth file finds its sidecar
  ExpectSameCamera(img, back);
  ASSERT_EQ(back.depth.size(), img.depth.size());
  for (size_t i = 0; i < img.depth.size(); ++i) {
    if (std::isnan(img.depth[i])) {
      EXPECT_TRUE(std::isnan(back.depth[i])) << i;
    } else {
      EXPECT_NEAR(back.depth[i], std::round(1000.0 * img.depth[i]) / 1000.0, 1e-6) << i;
    }
  }
}

TEST(RangeImageIoTest, TiffRoundTripIsExact) {
  const auto dir = testing::MakeTempDir("range_tiff");
  const RangeImage img = MakeImage(33, 17);
  SaveRangeImage(img, dir / "scan.json", RangeDepthEncoding::kTiffFloat32Metres);
  const RangeImage back = LoadRangeImage(dir / "scan.json");
  ExpectSameCamera(img, back);
  for (size_t i = 0; i < img.depth.size(); ++i) {
    if (std::isnan(img.depth[i])) {
      EXPECT_TRUE(std::isnan(back.depth[i]));
    } else {
      EXPECT_EQ(back.depth[i], img.depth[i]);
    }
  }
}

TEST(RangeImageIoTest, WrongSizeAndBadSidecarsAreClearErrors) {
  const auto dir = testing::MakeTempDir("range_bad");
  SaveRangeImage(MakeImage(40, 30), dir / "scan.json");
  std::string json = testing::ReadFile(dir / "scan.json");
  const std::string fixed = json;
  json.replace(json.find("\"width\": 40"), 11, "\"width\": 64");
  testing::WriteFile(dir / "scan.json", json);
  try {
    LoadRangeImage(dir / "scan.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "scan.json").string() + ": depth 'scan.png': expected 64x30 pixels (width, height from the sidecar), got 40x30");
  }
  std::string unknown = fixed;
  unknown.replace(unknown.find("\"units\""), 7, "\"colour\"");
  testing::WriteFile(dir / "scan.json", unknown);
  EXPECT_THROW(LoadRangeImage(dir / "scan.json"), InputError);
  EXPECT_THROW(ParseRangeImage(fixed, "not a png", "png", "mem.json"), InputError);
  EXPECT_THROW(ParseRangeImage(fixed, "x", "bmp", "mem.json"), InputError);
  EXPECT_THROW(ParseRangeImage("{", "", "png", "mem.json"), InputError);
  // An 8-bit PNG is not a millimetre depth image.
  const auto dir2 = testing::MakeTempDir("range_8bit");
  RangeImage img = MakeImage(4, 4);
  SaveRangeImage(img, dir2 / "a.json", RangeDepthEncoding::kTiffFloat32Metres);
  const std::string tiff = testing::ReadFile(dir2 / "a.tiff");
  try {
    ParseRangeImage(testing::ReadFile(dir2 / "a.json"), tiff, "png", "a.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "a.json: depth 'a.tiff': expected a 16-bit PNG of depth in millimetres");
  }
}

TEST(RangeImageIoTest, AllInvalidLoadsAndStrictPngRefusesOutOfRange) {
  const auto dir = testing::MakeTempDir("range_invalid");
  RangeImage img = MakeImage(8, 8);
  std::fill(img.depth.begin(), img.depth.end(), std::nanf(""));
  SaveRangeImage(img, dir / "empty.json");
  EXPECT_EQ(CountValidPixels(LoadRangeImage(dir / "empty.json")), 0);
  img.depth[3] = 70.0f;  // beyond 65.535 m
  EXPECT_THROW(SaveRangeImage(img, dir / "far.json", RangeDepthEncoding::kPng16Millimetres, true), InputError);
  SaveRangeImage(img, dir / "far.json");
  EXPECT_EQ(CountValidPixels(LoadRangeImage(dir / "far.json")), 0);
  EXPECT_THROW(SaveRangeImage(img, dir / "far.png"), InputError);
}

TEST(RangeImageIoTest, SidecarLengthUnitScalesTheCameraPositionOnly) {
  const auto dir = testing::MakeTempDir("range_units");
  RangeImage img = MakeImage(4, 3);
  img.X_WC = Eigen::Isometry3d::Identity();
  img.X_WC.translation() = Eigen::Vector3d(0.25, -0.5, 1.0);
  SaveRangeImage(img, dir / "u.json");
  std::string json = testing::ReadFile(dir / "u.json");
  json.replace(json.find("\"length\": \"m\""), 13, "\"length\": \"mm\"");
  const RangeImage mm = ParseRangeImage(json, testing::ReadFile(dir / "u.png"), "png", "u.json");
  EXPECT_TRUE(mm.X_WC.translation().isApprox(Eigen::Vector3d(0.00025, -0.0005, 0.001), 1e-12));
  EXPECT_NEAR(mm.depth[1], std::round(1000.0 * img.depth[1]) / 1000.0, 1e-6);  // depth stays in mm
}

}  // namespace
}  // namespace pbd
