#include "apmap/formats/text/text_fields.h"

#include <gtest/gtest.h>

#include <sstream>

#include "formats/parse_error_of.h"

namespace apmap::formats {
namespace {

using testing::ParseErrorOf;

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
  CsvHeader header(f, reader);
  EXPECT_EQ(header.Find("bssid"), 1u);
  EXPECT_FALSE(header.Find("x_m").has_value());
  EXPECT_THROW(header.Require("x_m", reader), ParseError);
}

TEST(TextFields, DuplicateColumnIsAnErrorNamingItAndTheLine) {
  std::istringstream in("t_s,bssid,rssi_dbm,x_m,y_m,e_m, x_m\n");
  LineReader reader(in, "m.csv");
  std::string_view line;
  ASSERT_TRUE(reader.Next(line));
  std::vector<std::string_view> f;
  SplitFields(line, ',', f);
  EXPECT_EQ(ParseErrorOf([&] { CsvHeader header(f, reader); }),
            "m.csv:1: duplicate column 'x_m' in header (columns 4 and 7): which one holds the "
            "data is ambiguous");
  // Empty names (a leading index column, trailing commas) may repeat.
  SplitFields(",ts,x,,", ',', f);
  EXPECT_EQ(ParseErrorOf([&] { CsvHeader header(f, reader); }), "no error");
}

TEST(TextFields, LineReaderRefusesAnEndlessLine) {
  // /dev/zero or a binary file: no line end for more than kMaxLineBytes.
  std::istringstream in("t_s\n" + std::string(LineReader::kMaxLineBytes + 5, '\0'));
  LineReader reader(in, "zero");
  std::string_view line;
  ASSERT_TRUE(reader.Next(line));
  EXPECT_EQ(line, "t_s");
  EXPECT_EQ(ParseErrorOf([&] { reader.Next(line); }).rfind("zero:2: line longer than 1 MiB", 0),
            0u);
}

TEST(TextFields, LineReaderReadsLongLinesAndLastLinesWithoutLineEnd) {
  const std::string long_line(100000, 'x');
  const std::string exact(255, 'y');  // fills the first buffer exactly
  std::istringstream in(long_line + "\n\n" + exact + "\n" + exact + "\r\nlast");
  LineReader reader(in, "f");
  std::string_view line;
  ASSERT_TRUE(reader.Next(line));
  EXPECT_EQ(line, long_line);
  ASSERT_TRUE(reader.Next(line));
  EXPECT_EQ(line, "");
  ASSERT_TRUE(reader.Next(line));
  EXPECT_EQ(line, exact);
  ASSERT_TRUE(reader.Next(line));
  EXPECT_EQ(line, exact);
  ASSERT_TRUE(reader.Next(line));
  EXPECT_EQ(line, "last");
  EXPECT_FALSE(reader.Next(line));
  EXPECT_EQ(reader.line_number(), 5u);
}

TEST(TextFields, CrOnlyLineEndingsAreRefusedWithAReason) {
  std::istringstream in("t_s,x\r1,2\r3,4\r");
  LineReader reader(in, "mac.csv");
  std::string_view line;
  EXPECT_EQ(ParseErrorOf([&] {
              reader.Next(line);
            }).rfind("mac.csv:1: CR-only (old Mac) line endings are not supported", 0),
            0u);
}

TEST(ParseError, ControlBytesOfTheInputAreEscaped) {
  const ParseError e("evil\x1b[2J.csv", 3, "bad value 'a\x1b]0;title\x07\tb\x7f'");
  EXPECT_STREQ(e.what(), "evil\\x1b[2J.csv:3: bad value 'a\\x1b]0;title\\x07\\x09b\\x7f'");
  EXPECT_EQ(e.reason(), "bad value 'a\x1b]0;title\x07\tb\x7f'");  // as given
  // UTF-8 text stays; C1 controls (U+009B CSI) and invalid bytes are escaped.
  EXPECT_EQ(EscapeForMessage("Kołakowski µT –"), "Kołakowski µT –");
  EXPECT_EQ(EscapeForMessage("a\xC2\x9B"
                             "1m\xFF\xC3"),
            "a\\xc2\\x9b1m\\xff\\xc3");
  EXPECT_EQ(EscapeForMessage("\xED\xA0\x80"), "\\xed\\xa0\\x80");  // a surrogate
  ParseReport report;
  report.Warn("f", 1, "skipped '\r\n'");
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_EQ(report.warnings[0], "f:1: skipped '\\x0d\\x0a'");
  EXPECT_EQ(QuoteForMessage("\x1b[31mred"), "'\\x1b[31mred'");
}

}  // namespace
}  // namespace apmap::formats
