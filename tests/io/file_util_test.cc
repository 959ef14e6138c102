#include "io/file_util.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

TEST(FileUtilTest, AtomicWriteKeepsBackup) {
  const auto dir = testing::MakeTempDir("file_util_atomic");
  const auto path = dir / "session.json";
  WriteFileAtomic(path, "first");
  EXPECT_EQ(ReadFileBytes(path), "first");
  EXPECT_FALSE(std::filesystem::exists(dir / "session.json.bak"));
  WriteFileAtomic(path, "second");
  EXPECT_EQ(ReadFileBytes(path), "second");
  EXPECT_EQ(ReadFileBytes(dir / "session.json.bak"), "first");
  EXPECT_FALSE(std::filesystem::exists(dir / "session.json.tmp"));
}

TEST(FileUtilTest, ReadErrorsNameTheFile) {
  const auto dir = testing::MakeTempDir("file_util_read");
  try {
    ReadFileBytes(dir / "missing.json");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read " + (dir / "missing.json").string() + ": no such file");
  }
  try {
    ReadFileBytes(dir);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read " + dir.string() + ": is a directory, expected a file");
  }
}

TEST(FileUtilTest, WriteIntoMissingFolderFailsCleanly) {
  const auto dir = testing::MakeTempDir("file_util_nofolder");
  EXPECT_THROW(WriteFileAtomic(dir / "no" / "such" / "x.json", "x"), InputError);
}

TEST(FileUtilTest, ResolveRelative) {
  EXPECT_EQ(ResolveRelative("/a/b", "c/../d.obj"), std::filesystem::path("/a/b/d.obj"));
  EXPECT_EQ(ResolveRelative("/a/b", "/x/y.obj"), std::filesystem::path("/x/y.obj"));
}

TEST(FileUtilTest, SafeFileStemKeepsNamesInsideTheFolder) {
  EXPECT_EQ(MakeSafeFileStem("utah_mit_hand"), "utah_mit_hand");
  EXPECT_EQ(MakeSafeFileStem("../../etc/x y"), "______etc_x_y");
  EXPECT_EQ(MakeSafeFileStem("a\"<b>"), "a__b_");
  EXPECT_EQ(MakeSafeFileStem(""), "_");
}

}  // namespace
}  // namespace pbd
