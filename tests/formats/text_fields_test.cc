#include "apmap/formats/text_fields.h"

#include <gtest/gtest.h>

#include <sstream>

namespace apmap::formats {
namespace {

TEST(TextFields, SplitKeepsEmptyFields) {
  std::vector<std::string_view> f;
  SplitFields("a;;b;", ';', f);
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0], "a");
  EXPECT_EQ(f[1], "");
  EXPECT_EQ(f[2], "b");
  EXPECT_EQ(f[3], "");
}

TEST(TextFields, StrictNumbers) {
  double v = 0;
  EXPECT_TRUE(ParseDouble(" -1.5e3 ", v));
  EXPECT_EQ(v, -1500.0);
  EXPECT_TRUE(ParseDouble("+2", v));
  EXPECT_FALSE(ParseDouble("1.5x", v));
  EXPECT_FALSE(ParseDouble("", v));
  EXPECT_FALSE(ParseDouble("nan", v));
  EXPECT_FALSE(ParseDouble("inf", v));
  EXPECT_FALSE(ParseDouble("1e999", v));
  std::int64_t i = 0;
  EXPECT_TRUE(ParseInt64("1574149352216", i));
  EXPECT_EQ(i, 1574149352216);
  EXPECT_FALSE(ParseInt64("12.5", i));
}

TEST(TextFields, LineReaderCountsLinesAndStripsCarriageReturn) {
  std::istringstream in("\xEF\xBB\xBFt_s,x\r\n1,2\r\n");
  LineReader reader(in, "f.csv");
  std::string_view line;
  ASSERT_TRUE(reader.Next(line));
  EXPECT_EQ(line, "t_s,x");
  ASSERT_TRUE(reader.Next(line));
  EXPECT_EQ(line, "1,2");
  EXPECT_EQ(reader.line_number(), 2u);
  try {
    reader.Fail("bad value");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_STREQ(e.what(), "f.csv:2: bad value");
    EXPECT_EQ(e.line(), 2u);
  }
  EXPECT_FALSE(reader.Next(line));
}

TEST(TextFields, HeaderByName) {
  std::istringstream in("");
  LineReader reader(in, "m.csv");
  std::vector<std::string_view> f;
  SplitFields("t_s, bssid ,rssi_dbm", ',', f);
  CsvHeader header(f);
  EXPECT_EQ(header.Find("bssid"), 1u);
  EXPECT_FALSE(header.Find("x_m").has_value());
  EXPECT_THROW(header.Require("x_m", reader), ParseError);
}

}  // namespace
}  // namespace apmap::formats
