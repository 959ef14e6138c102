#include "render/video.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/test_support.h"

namespace pbd::render {
namespace {

using ::testing::HasSubstr;

TEST(VideoWriterTest, WritesEveryFrameOfAWebm) {
  const auto dir = testing::MakeTempDir("video_webm");
  auto writer = VideoWriter::Make(dir / "v.webm", 15, 64, 48);
  for (int i = 0; i < 10; ++i) writer->Write(Image::Make(64, 48, static_cast<std::uint8_t>(20 * i), 100, 200));
  EXPECT_EQ(writer->Close(), 10);
  EXPECT_EQ(writer->Close(), 10);  // idempotent
  EXPECT_GT(std::filesystem::file_size(dir / "v.webm"), 100u);
  // The WebM/Matroska magic number (EBML header).
  const std::string bytes = testing::ReadFile(dir / "v.webm");
  ASSERT_GE(bytes.size(), 4u);
  EXPECT_EQ(static_cast<unsigned char>(bytes[0]), 0x1a);
  EXPECT_EQ(static_cast<unsigned char>(bytes[1]), 0x45);
  EXPECT_EQ(static_cast<unsigned char>(bytes[2]), 0xdf);
  EXPECT_EQ(static_cast<unsigned char>(bytes[3]), 0xa3);
}

TEST(VideoWriterTest, BadRequestsAreClearErrors) {
  const auto dir = testing::MakeTempDir("video_errors");
  try {
    VideoWriter::Make(dir / "v.mkv", 15, 64, 48);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected a .webm or .avi path"));
  }
  EXPECT_THROW(VideoWriter::Make(dir / "v.webm", 0, 64, 48), InputError);
  EXPECT_THROW(VideoWriter::Make(dir / "v.webm", 15, 63, 48), InputError);
  auto writer = VideoWriter::Make(dir / "v.avi", 10, 32, 32);
  try {
    writer->Write(Image::Make(16, 16));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("frame 0 is 16x16, expected 32x32"));
  }
}

}  // namespace
}  // namespace pbd::render
