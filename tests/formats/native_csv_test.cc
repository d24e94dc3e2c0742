#include "apmap/formats/logs/native_csv.h"

#include <gtest/gtest.h>

#include <sstream>

#include "formats/parse_error_of.h"

namespace apmap::formats {
namespace {

SensorLog Read(const std::string& text) {
  std::istringstream in(text);
  return ReadNativeCsv(in, "native.csv");
}

std::string ErrorOf(const std::string& text) {
  return testing::ParseErrorOf([&] { Read(text); });
}

TEST(NativeCsv, ReadsThreeStreams) {
  const SensorLog log = Read(
      "t_s,sensor,x,y,z\n"
      "0,accel,0.1,0.2,9.8\n"
      "0,gyro,-0.01,0.02,0.03\n"
      "0.5,mag,20.5,-3,-40\n"
      "0.01,accel,0.15,0.25,9.75\n");
  EXPECT_EQ(log.format, LogFormat::kNativeCsv);
  EXPECT_EQ(log.source, "native.csv");
  EXPECT_FALSE(log.HasAbsoluteTime());
  ASSERT_EQ(log.accel.size(), 2u);
  ASSERT_EQ(log.gyro.size(), 1u);
  ASSERT_EQ(log.mag.size(), 1u);
  EXPECT_EQ(log.accel[1].t_s, 0.01);
  EXPECT_EQ(log.accel[1].value.z(), 9.75);
  EXPECT_EQ(log.gyro[0].value.x(), -0.01);
  EXPECT_EQ(log.mag[0].t_s, 0.5);
  EXPECT_EQ(log.mag[0].value.y(), -3.0);
  EXPECT_EQ(log.report.records, 4u);
  EXPECT_EQ(log.report.lines, 5u);
  EXPECT_EQ(log.report.SkippedTotal(), 0u);
}

TEST(NativeCsv, TimeOrderPolicyPerStream) {
  const SensorLog log = Read(
      "t_s,sensor,x,y,z\n"
      "1.0,accel,0,0,9.8\n"
      "0.5,gyro,0,0,0\n"     // older than accel, but gyro is its own stream: kept
      "0.9,accel,0,0,9.8\n"  // older than the previous accel: dropped
      "1.0,accel,0,0,9.7\n"  // same time as the last kept accel: dropped
      "1.1,accel,0,0,9.6\n");
  ASSERT_EQ(log.accel.size(), 2u);
  EXPECT_EQ(log.accel[1].t_s, 1.1);
  EXPECT_EQ(log.gyro.size(), 1u);
  EXPECT_EQ(log.report.skipped.at("out-of-order accel"), 1u);
  EXPECT_EQ(log.report.skipped.at("duplicate-time accel"), 1u);
  ASSERT_EQ(log.report.warnings.size(), 2u);
  EXPECT_EQ(log.report.warnings[0], "native.csv:4: out-of-order accel sample dropped");
}

// One corrupt time stamp ten years ahead is dropped (more than kMaxTimeJumpS after the last
// sample); the samples after it continue the real clock and are kept.
TEST(NativeCsv, TimeJumpIsDroppedAndTheStreamContinues) {
  const SensorLog log = Read(
      "t_s,sensor,x,y,z\n"
      "1.0,accel,0,0,9.8\n"
      "315360001.0,accel,0,0,9.8\n"
      "1.1,accel,0,0,9.7\n"
      "1.2,accel,0,0,9.6\n");
  ASSERT_EQ(log.accel.size(), 3u);
  EXPECT_EQ(log.accel[2].t_s, 1.2);
  EXPECT_EQ(log.report.skipped.at("time-jump accel"), 1u);
  ASSERT_EQ(log.report.warnings.size(), 1u);
  EXPECT_EQ(log.report.warnings[0], "native.csv:3: time-jump accel sample dropped");
}

TEST(NativeCsv, SkipsUnknownSensorsAndBlankLines) {
  const SensorLog log = Read("t_s,sensor,x,y,z\n0,baro,1,2,3\n\n0,accel,1,2,3\n");
  EXPECT_EQ(log.accel.size(), 1u);
  EXPECT_EQ(log.report.skipped.at("unknown sensor 'baro'"), 1u);
  EXPECT_EQ(log.report.skipped.at("blank line"), 1u);
}

TEST(NativeCsv, Errors) {
  EXPECT_EQ(ErrorOf(""), "native.csv: empty file");
  EXPECT_EQ(ErrorOf("t,sensor,x,y,z\n"),
            "native.csv:1: expected the header 't_s,sensor,x,y,z', found 't,sensor,x,y,z'");
  EXPECT_EQ(ErrorOf("t_s,sensor,x,y,z\n0,accel,1,2,3\n0.1,accel,1,2\n"),
            "native.csv:3: expected 5 fields (t_s,sensor,x,y,z), found 4");
  EXPECT_EQ(ErrorOf("t_s,sensor,x,y,z\n0,accel,1,2,3\n0.1,accel,1,abc,3\n"),
            "native.csv:3: y: not a finite number: 'abc'");
  EXPECT_EQ(ErrorOf("t_s,sensor,x,y,z\nnan,gyro,1,2,3\n"),
            "native.csv:2: t_s: not a finite number: 'nan'");
  EXPECT_EQ(ErrorOf("t_s,sensor,x,y,z\n"),
            "native.csv: no sensor samples or WiFi scans in this native-csv log");
  EXPECT_EQ(ErrorOf("t_s,sensor,x,y,z\n0,baro,1,2,3\n"),
            "native.csv: no sensor samples or WiFi scans in this native-csv log (skipped: "
            "unknown sensor 'baro'=1)");
}

TEST(NativeCsv, WriteThenReadGivesTheSameSamples) {
  SensorLog log;
  log.accel = {{0.0, {0.1, 0.2, 9.81}}, {0.02, {1.0 / 3.0, -2e-7, 9.8}}};
  log.gyro = {{0.0, {1e-3, 2e-3, 3e-3}}, {0.01, {0.1, 0.2, 0.3}}};
  log.mag = {{0.015, {20.0, -30.0, 45.123456789012345}}};
  std::ostringstream out;
  WriteNativeCsv(out, log);
  EXPECT_EQ(out.str().substr(0, out.str().find('\n', 40) + 1),
            "t_s,sensor,x,y,z\n0,accel,0.1,0.2,9.81\n0,gyro,0.001,0.002,0.003\n");
  const SensorLog back = Read(out.str());
  ASSERT_EQ(back.accel.size(), 2u);
  ASSERT_EQ(back.gyro.size(), 2u);
  ASSERT_EQ(back.mag.size(), 1u);
  EXPECT_EQ(back.accel[1].t_s, 0.02);
  EXPECT_EQ(back.accel[1].value, log.accel[1].value);  // shortest round-trip form is exact
  EXPECT_EQ(back.mag[0].value, log.mag[0].value);
  EXPECT_EQ(back.gyro[1].t_s, 0.01);
}

}  // namespace
}  // namespace apmap::formats
