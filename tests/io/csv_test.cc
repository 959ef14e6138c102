#include "io/csv.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;

std::string CsvErrorOf(std::string_view text) {
  try {
    ParseCsv(text, "x.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CsvTest, ParsesHeaderRowsCommentsAndQuotes) {
  const CsvTable t = ParseCsv("# units: m\n\nt, a ,\"b,c\"\n0, 1.5, \"x \"\"y\"\"\"\n# mid\n1,-2e-3,z\n", "x.csv");
  ASSERT_EQ(t.header, (std::vector<std::string>{"t", "a", "b,c"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][2], "x \"y\"");
  EXPECT_EQ(t.row_lines[0], 4);
  EXPECT_EQ(t.row_lines[1], 6);
  EXPECT_EQ(t.comments, (std::vector<std::string>{"units: m", "mid"}));
  EXPECT_DOUBLE_EQ(t.Number(0, t.RequireColumn("a")), 1.5);
  EXPECT_DOUBLE_EQ(t.Number(1, 1), -0.002);
}

TEST(CsvTest, HandlesCrLfAndBom) {
  const CsvTable t = ParseCsv("\xEF\xBB\xBFt,a\r\n0,1\r\n", "x.csv");
  ASSERT_EQ(t.header.size(), 2u);
  EXPECT_EQ(t.header[0], "t");
  EXPECT_DOUBLE_EQ(t.Number(0, 1), 1.0);
}

TEST(CsvTest, ErrorsNameLineAndColumn) {
  EXPECT_EQ(CsvErrorOf(""), "x.csv: empty file, expected a header line");
  EXPECT_EQ(CsvErrorOf("t,a\n0,1,2\n"), "x.csv:2: expected 2 fields (as the header), got 3");
  EXPECT_EQ(CsvErrorOf("t,a\n0,\"1\n"), "x.csv:2: unterminated quoted field");
  EXPECT_EQ(CsvErrorOf("t,t\n"), "x.csv:1: duplicate header column 't'");
  EXPECT_EQ(CsvErrorOf("t,,a\n"), "x.csv:1: header column 2 has no name");
  const CsvTable t = ParseCsv("t,a\n0,abc\n1,nan\n2,\n3,1e999\n", "x.csv");
  auto number_error = [&](size_t row, bool allow_nan) {
    try {
      t.Number(row, 1, allow_nan);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(number_error(0, false), "x.csv:2: column 'a': expected a number, got 'abc'");
  EXPECT_EQ(number_error(1, false), "x.csv:3: column 'a': expected a finite number, got nan");
  EXPECT_TRUE(std::isnan(t.Number(1, 1, true)));
  EXPECT_TRUE(std::isnan(t.Number(2, 1, true)));
  EXPECT_EQ(number_error(2, false), "x.csv:4: column 'a': expected a number, got ''");
  EXPECT_EQ(number_error(3, false), "x.csv:5: column 'a': expected a number, got '1e999'");
  EXPECT_THAT(CsvErrorOf(std::string("t\n\0\n", 4)), HasSubstr("NUL byte"));
  try {
    t.RequireColumn("b");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "x.csv: missing column 'b'");
  }
}

TEST(CsvTest, ParseNumberIsStrict) {
  EXPECT_EQ(ParseNumber(" 2.5 "), 2.5);
  EXPECT_EQ(ParseNumber("+3"), 3.0);
  EXPECT_FALSE(ParseNumber("2.5m").has_value());
  EXPECT_FALSE(ParseNumber("").has_value());
  EXPECT_FALSE(ParseNumber("0x10").has_value());
  EXPECT_TRUE(std::isinf(*ParseNumber("-inf")));
}

}  // namespace
}  // namespace pbd
