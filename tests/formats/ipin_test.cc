#include "apmap/formats/logs/ipin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "formats/parse_error_of.h"
#include "test_data.h"

namespace apmap::formats {
namespace {

using apmap::testing::FixturePath;

std::string ErrorOf(const std::filesystem::path& path) {
  return testing::ParseErrorOf([&] { ReadIpin(path); });
}

std::string ErrorOfText(const std::string& text) {
  return testing::ParseErrorOf([&] {
    std::istringstream in(text);
    ReadIpin(in, "log.txt");
  });
}

// Local east/north offsets of a small (lat, lon) step from the WGS84 radii of curvature
// (meridian M, prime vertical N): an oracle independent of GeographicLib, good to ~1e-7 m for
// steps of a few metres.
void SmallOffset(double lat0_deg, double lon0_deg, double lat_deg, double lon_deg, double& east,
                 double& north) {
  constexpr double a = 6378137.0, f = 1.0 / 298.257223563;
  const double e2 = f * (2.0 - f);
  const double phi = (lat0_deg + lat_deg) / 2.0 * M_PI / 180.0;
  const double w = 1.0 - e2 * std::sin(phi) * std::sin(phi);
  const double n = a / std::sqrt(w), m = a * (1.0 - e2) / (w * std::sqrt(w));
  east = (lon_deg - lon0_deg) * M_PI / 180.0 * n * std::cos(phi);
  north = (lat_deg - lat0_deg) * M_PI / 180.0 * m;
}

TEST(Ipin, WalkFixture) {
  const SensorLog log = ReadIpin(FixturePath("ipin/ipin_walk.txt"));
  EXPECT_EQ(log.format, LogFormat::kIpin);
  EXPECT_FALSE(log.HasAbsoluteTime());
  ASSERT_EQ(log.accel.size(), 200u);
  EXPECT_EQ(log.accel.front().t_s, 0.0542);  // AppTimestamp
  EXPECT_EQ(log.accel.front().value, Eigen::Vector3d(-1.01514, 8.26000, 6.81535));
  EXPECT_EQ(log.accel.back().t_s, 4.0345);
  EXPECT_EQ(log.accel.back().value, Eigen::Vector3d(-0.67213, 9.05406, 6.52401));
  EXPECT_EQ(log.gyro.size(), 200u);
  EXPECT_EQ(log.gyro.front().t_s, 0.0553);
  EXPECT_EQ(log.mag.size(), 100u);
  EXPECT_EQ(log.mag.front().value.z(), -39.4);

  ASSERT_EQ(log.wifi.size(), 3u);
  EXPECT_EQ(log.wifi[0].t_s, 0.651);
  ASSERT_EQ(log.wifi[0].observations.size(), 3u);
  EXPECT_EQ(log.wifi[0].observations[0].ssid, "SSID2023_0001");
  EXPECT_EQ(log.wifi[0].observations[0].bssid, "20:23:00:00:00:01");
  EXPECT_EQ(log.wifi[0].observations[0].freq_mhz, 2437.0);
  EXPECT_EQ(log.wifi[0].observations[0].rssi_dbm, -60.0);
  EXPECT_EQ(log.wifi[0].observations[2].ssid, "");
  ASSERT_EQ(log.wifi[1].observations.size(), 3u);  // the repeated BSSID: first kept
  EXPECT_EQ(log.wifi[1].observations[1].ssid, "Cafe;Bar");
  EXPECT_EQ(log.wifi[1].observations[1].bssid, "20:23:00:00:00:0a");
  EXPECT_EQ(log.wifi[1].observations[2].rssi_dbm, -69.0);
  EXPECT_EQ(log.wifi[2].observations.size(), 1u);

  ASSERT_EQ(log.truth.size(), 3u);
  EXPECT_EQ(log.truth[0].t_s, 0.5);
  EXPECT_EQ(log.truth[0].x_m, 0.0);
  EXPECT_EQ(log.truth[0].y_m, 0.0);
  EXPECT_TRUE(log.truth[0].has_floor);
  EXPECT_EQ(log.truth[0].floor, 0);
  double east = 0, north = 0;
  SmallOffset(49.461316433032, 11.110964442580, 49.461334433032, 11.111004442580, east, north);
  EXPECT_NEAR(log.truth[2].x_m, east, 1e-3);
  EXPECT_NEAR(log.truth[2].y_m, north, 1e-3);
  EXPECT_NEAR(log.truth[2].y_m, 2.0, 0.01);  // 1.8e-5 deg of latitude ≈ 2.0 m
  EXPECT_DOUBLE_EQ(log.origin_lat_deg, 49.461316433032);
  EXPECT_DOUBLE_EQ(log.origin_lon_deg, 11.11096444258);
  EXPECT_EQ(log.metadata.at("building"), "100");

  const auto& skipped = log.report.skipped;
  EXPECT_EQ(skipped.at("PRES"), 8u);
  EXPECT_EQ(skipped.at("AHRS"), 8u);
  for (const char* tag : {"GNSS", "BLE4", "LIGH", "PROX", "SOUN", "XYZW"}) {
    EXPECT_EQ(skipped.at(tag), 1u) << tag;
  }
  EXPECT_EQ(skipped.at("blank line"), 1u);
  EXPECT_EQ(skipped.at("out-of-order accel"), 1u);
  EXPECT_EQ(skipped.at("duplicate-time gyro"), 1u);
  EXPECT_EQ(skipped.at("duplicate bssid in wifi scan"), 1u);
  EXPECT_EQ(log.report.SkippedTotal(), 26u);
  EXPECT_EQ(log.report.lines, 546u);
  ASSERT_EQ(log.report.warnings.size(), 2u);
  EXPECT_NE(log.report.warnings[0].find("ipin_walk.txt:144: out-of-order accel"),
            std::string::npos);
  EXPECT_NE(log.report.warnings[1].find("ipin_walk.txt:228: duplicate-time gyro"),
            std::string::npos);
}

TEST(Ipin, GivenOriginIsUsed) {
  IpinOptions options;
  options.origin_lat_deg = 49.461325433032;  // the second POSI point
  options.origin_lon_deg = 11.110984442580;
  const SensorLog log = ReadIpin(FixturePath("ipin/ipin_walk.txt"), options);
  ASSERT_EQ(log.truth.size(), 3u);
  EXPECT_NEAR(log.truth[1].x_m, 0.0, 1e-9);
  EXPECT_NEAR(log.truth[1].y_m, 0.0, 1e-9);
  EXPECT_NEAR(log.truth[0].y_m, -1.0, 0.01);
  EXPECT_DOUBLE_EQ(log.origin_lat_deg, 49.461325433032);
  options.origin_lon_deg = 200.0;
  EXPECT_THROW(ReadIpin(FixturePath("ipin/ipin_walk.txt"), options), std::invalid_argument);
  options.origin_lon_deg = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ReadIpin(FixturePath("ipin/ipin_walk.txt"), options), std::invalid_argument);
}

TEST(Ipin, Errors) {
  EXPECT_NE(ErrorOf(FixturePath("ipin/ipin_bad_number.txt"))
                .find("ipin_bad_number.txt:4: y: not a finite number: '8.2x340'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(FixturePath("ipin/ipin_short_wifi.txt"))
                .find("ipin_short_wifi.txt:3: WIFI: expected 7 fields (tag, AppTimestamp, "
                      "SensorTimestamp, SSID, BSSID, frequency, RSS), found 6"),
            std::string::npos);
  EXPECT_EQ(ErrorOfText(""), "log.txt: empty file");
  EXPECT_EQ(ErrorOfText("% only a comment\n"),
            "log.txt: no sensor samples or WiFi scans in this ipin log");
  EXPECT_EQ(ErrorOfText("ACCE;0.1;5.1;1;2;3;3\nhello world\n"),
            "log.txt:2: not an IPIN record (expected TAG;AppTimestamp;...): 'hello world'");
  EXPECT_EQ(ErrorOfText("GYRO;nan;5.1;1;2;3;3\n"),
            "log.txt:1: AppTimestamp: not a finite number: 'nan'");
  EXPECT_EQ(ErrorOfText("POSI;1.0;1;91.5;11.1;0;100\n"),
            "log.txt:1: POSI: latitude/longitude out of range: '91.5', '11.1'");
  EXPECT_EQ(ErrorOfText("POSI;1.0;1;49.5;11.1;first;100\n"),
            "log.txt:1: POSI floor: not an integer floor number: 'first'");
  EXPECT_EQ(ErrorOfText("WIFI;0.651;65094.18;SSID;20:23:00:00:00;2437;-60\n"),
            "log.txt:1: WIFI: MAC_BSSID is not a MAC address: '20:23:00:00:00'");
}

TEST(Ipin, TimeGoingBackwardsIsDroppedPerStream) {
  std::istringstream in(
      "ACCE;1.0;5.1;1;2;3;3\n"
      "WIFI;0.5;5.0;A;20:23:00:00:00:01;2437;-60\n"  // older than the accel row: own stream, kept
      "ACCE;0.9;5.0;1;2;3;3\n"
      "WIFI;0.4;5.0;A;20:23:00:00:00:01;2437;-60\n"
      "ACCE;1.1;5.2;1;2;3;3\n");
  const SensorLog log = ReadIpin(in, "t.txt");
  EXPECT_EQ(log.accel.size(), 2u);
  EXPECT_EQ(log.wifi.size(), 1u);
  EXPECT_EQ(log.report.skipped.at("out-of-order accel"), 1u);
  EXPECT_EQ(log.report.skipped.at("out-of-order wifi"), 1u);
}

}  // namespace
}  // namespace apmap::formats
