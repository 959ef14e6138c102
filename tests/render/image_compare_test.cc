#include "render/image_compare.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/test_support.h"

namespace pbd::render {
namespace {

Image MakeRamp(int w, int h) {
  Image image = Image::Make(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = image.at(x, y);
      p[0] = static_cast<std::uint8_t>(x * 7), p[1] = static_cast<std::uint8_t>(y * 5), p[2] = 100;
    }
  }
  return image;
}

TEST(ImageCompareTest, CountsPixelsBeyondTheTolerance) {
  const Image expected = MakeRamp(10, 10);
  Image actual = expected;
  actual.at(3, 4)[1] += 8;   // within tolerance 8
  actual.at(5, 5)[2] += 9;   // beyond
  actual.at(6, 1)[0] -= 40;  // beyond
  const ImageCompareResult r = CompareImages(actual, expected, {.channel_tolerance = 8, .max_differing_fraction = 0.02});
  EXPECT_EQ(r.differing_pixels, 2);
  EXPECT_DOUBLE_EQ(r.differing_fraction, 0.02);
  EXPECT_EQ(r.max_channel_difference, 40);
  EXPECT_TRUE(r.matches);
  EXPECT_EQ(r.message, "images match: 2 of 100 pixels (2%) differ by more than 8 (allowed 2%), largest channel difference 40");
  EXPECT_FALSE(CompareImages(actual, expected, {.channel_tolerance = 8, .max_differing_fraction = 0.01}).matches);
  EXPECT_TRUE(CompareImages(actual, expected, {.channel_tolerance = 40, .max_differing_fraction = 0}).matches);
}

TEST(ImageCompareTest, SizeMismatchNeverMatches) {
  const ImageCompareResult r = CompareImages(MakeRamp(10, 10), MakeRamp(10, 11), {});
  EXPECT_FALSE(r.matches);
  EXPECT_TRUE(r.size_mismatch);
  EXPECT_EQ(r.message, "image size differs: expected 10x11, got 10x10");
  EXPECT_THROW(CompareImages(MakeRamp(2, 2), MakeRamp(2, 2), {.channel_tolerance = 256}), InputError);
}

TEST(ImageCompareTest, SnapshotWritesActualAndDiffOnFailureAndUpdates) {
  const auto dir = testing::MakeTempDir("image_compare_snapshot");
  const Image expected = MakeRamp(32, 8);
  SaveImagePng(expected, dir / "golden" / "view.png");
  EXPECT_EQ(LoadImageFile(dir / "golden" / "view.png").rgb, expected.rgb);  // PNG round trip is lossless
  EXPECT_TRUE(CheckSnapshot(expected, dir / "golden" / "view.png", dir / "fail", {}, false).matches);
  EXPECT_FALSE(std::filesystem::exists(dir / "fail"));

  Image actual = expected;
  for (int x = 0; x < 32; ++x) actual.at(x, 2)[0] = 255;
  const ImageCompareResult r = CheckSnapshot(actual, dir / "golden" / "view.png", dir / "fail", {}, false);
  EXPECT_FALSE(r.matches);
  EXPECT_EQ(r.actual_path, dir / "fail" / "view_actual.png");
  EXPECT_EQ(r.diff_path, dir / "fail" / "view_diff.png");
  EXPECT_EQ(LoadImageFile(r.actual_path).rgb, actual.rgb);
  const Image diff = LoadImageFile(r.diff_path);
  EXPECT_EQ(diff.at(30, 2)[0], 128 + (255 - 30 * 7));  // red, brighter with the difference
  EXPECT_EQ(diff.at(2, 2)[0], 255);                   // capped
  EXPECT_EQ(diff.at(30, 2)[1], 0);
  EXPECT_EQ(diff.at(0, 0)[1], diff.at(0, 0)[0]);       // unchanged pixels are grey

  const ImageCompareResult u = CheckSnapshot(actual, dir / "golden" / "view.png", dir / "fail2", {}, true);
  EXPECT_TRUE(u.matches);
  EXPECT_TRUE(u.updated);
  EXPECT_TRUE(CheckSnapshot(actual, dir / "golden" / "view.png", dir / "fail2", {}, false).matches);

  // Refreshing with an image within the tolerance keeps the golden as it is.
  Image close = actual;
  close.at(5, 5)[1] = static_cast<std::uint8_t>(close.at(5, 5)[1] + 3);
  const ImageCompareResult kept = CheckSnapshot(close, dir / "golden" / "view.png", dir / "fail2", {}, true);
  EXPECT_TRUE(kept.matches);
  EXPECT_FALSE(kept.updated);
  EXPECT_EQ(LoadImageFile(dir / "golden" / "view.png").rgb, actual.rgb);

  const ImageCompareResult missing = CheckSnapshot(actual, dir / "golden" / "none.png", dir / "fail3", {}, false);
  EXPECT_FALSE(missing.matches);
  EXPECT_THAT(missing.message, ::testing::HasSubstr("is missing"));
  EXPECT_TRUE(std::filesystem::exists(dir / "fail3" / "none_actual.png"));
}

TEST(ImageTest, LoadRejectsMissingAndUndecodableFiles) {
  const auto dir = testing::MakeTempDir("image_load");
  EXPECT_THAT([&] { LoadImageFile(dir / "nope.png"); },
              ::testing::ThrowsMessage<InputError>(::testing::StrEq("cannot read image " + (dir / "nope.png").string() + ": no such file")));
  testing::WriteFile(dir / "bad.png", "not a png");
  EXPECT_THAT([&] { LoadImageFile(dir / "bad.png"); },
              ::testing::ThrowsMessage<InputError>(::testing::StrEq((dir / "bad.png").string() + ": cannot decode image")));
  EXPECT_THROW(SaveImagePng(Image{}, dir / "empty.png"), InputError);
}

}  // namespace
}  // namespace pbd::render
