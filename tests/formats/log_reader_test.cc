#include "apmap/formats/logs/log_reader.h"

#include <gtest/gtest.h>

#include <sstream>
#include <streambuf>

#include "formats/parse_error_of.h"
#include "test_data.h"

namespace apmap::formats {
namespace {

using apmap::testing::FixturePath;

std::string ErrorOf(const std::string& text) {
  return testing::ParseErrorOf([&] {
    std::istringstream in(text);
    ReadSensorLog(in, "x.log");
  });
}

// A stream that cannot seek (like a pipe): tellg() fails.
class NoSeekBuffer : public std::streambuf {
 public:
  explicit NoSeekBuffer(std::string text) : text_(std::move(text)) {
    setg(text_.data(), text_.data(), text_.data() + text_.size());
  }

 private:
  std::string text_;
};

TEST(LogReader, DetectsEveryFormatFromItsFixture) {
  EXPECT_EQ(ReadSensorLog(FixturePath("msilc/5dd3bbcc44333f00067aa7fc.txt")).format,
            LogFormat::kMsIlc);
  EXPECT_EQ(ReadSensorLog(FixturePath("msilc/quirks.txt")).format, LogFormat::kMsIlc);
  EXPECT_EQ(ReadSensorLog(FixturePath("ipin/ipin_walk.txt")).format, LogFormat::kIpin);
  const SensorLog oxford =
      ReadSensorLog(FixturePath("oxford/user1_hand_1506421989895_first600.csv"));
  EXPECT_EQ(oxford.format, LogFormat::kOxfordSteps);
  EXPECT_EQ(oxford.accel.size(), 599u);  // the whole file, not from line 2
  const SensorLog native = ReadSensorLog(FixturePath("native/walk_excerpt.csv"));
  EXPECT_EQ(native.format, LogFormat::kNativeCsv);
  EXPECT_GT(native.accel.size(), 0u);
}

TEST(LogReader, DetectionRules) {
  EXPECT_EQ(DetectLogFormat("t_s,sensor,x,y,z"), LogFormat::kNativeCsv);
  EXPECT_EQ(DetectLogFormat("#\tstartTime:1574155836828"), LogFormat::kMsIlc);
  EXPECT_EQ(DetectLogFormat("1574155836833\tTYPE_DIST1\t1\t2\t3"), LogFormat::kMsIlc);
  EXPECT_EQ(DetectLogFormat("% comment"), LogFormat::kIpin);
  EXPECT_EQ(DetectLogFormat("ACCE;0.0542;65093.5471;-1.01514;8.26000;6.21535;3"), LogFormat::kIpin);
  EXPECT_EQ(DetectLogFormat("1012461540465,0.0,0.0,0.0,0,0,0"), LogFormat::kOxfordSteps);
  EXPECT_EQ(DetectLogFormat("1012461540465,0.0,0.0,0.0,0,0"), std::nullopt);
  EXPECT_EQ(DetectLogFormat("acce;1;2"), std::nullopt);
  EXPECT_EQ(DetectLogFormat("# plain comment"), std::nullopt);
}

TEST(LogReader, Errors) {
  EXPECT_EQ(ErrorOf(""), "x.log: empty file");
  EXPECT_EQ(ErrorOf("\n  \n"), "x.log: empty file");
  EXPECT_EQ(ErrorOf("\nhello,world\n"),
            "x.log:2: unknown log format: 'hello,world' matches none of ms-ilc ('#\\t' header or "
            "'<ms>\\tTYPE_...'), ipin ('%' comment or 'TAG;...'), oxford-steps (t_ns,ax,ay,az,3 "
            "counts), native-csv (header 't_s,sensor,x,y,z')");
  EXPECT_NE(ErrorOf("t_s,bssid,ssid,freq_mhz,rssi_dbm,x_m,y_m,e_m,floor,device\n")
                .find("x.log:1: this is a measurement file"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("t_s,sensor,x,y,z\n0,accel,1,2\n"),
            "x.log:2: expected 5 fields (t_s,sensor,x,y,z), found 4");
  try {
    ReadSensorLog(FixturePath("no/such/file.txt"));
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 0u);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(LogReader, ReadsFromAStreamThatCannotSeek) {
  NoSeekBuffer buffer("\xEF\xBB\xBF% comment\nACCE;0.1;5.1;1;2;3;3\nACCE;0.2;5.2;1;2;3;3\n");
  std::istream in(&buffer);
  const SensorLog log = ReadSensorLog(in, "pipe");
  EXPECT_EQ(log.format, LogFormat::kIpin);
  EXPECT_EQ(log.accel.size(), 2u);
  EXPECT_EQ(log.report.lines, 3u);
}

TEST(LogReader, FormatNames) {
  EXPECT_EQ(ToString(LogFormat::kMsIlc), "ms-ilc");
  EXPECT_EQ(ToString(LogFormat::kIpin), "ipin");
  EXPECT_EQ(ToString(LogFormat::kOxfordSteps), "oxford-steps");
  EXPECT_EQ(ToString(LogFormat::kNativeCsv), "native-csv");
}

}  // namespace
}  // namespace apmap::formats
