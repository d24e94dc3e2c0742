#include "apmap/formats/logs/ms_ilc.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "formats/parse_error_of.h"
#include "test_data.h"

namespace apmap::formats {
namespace {

using apmap::testing::FixturePath;

std::string ErrorOf(const std::string& text) {
  return testing::ParseErrorOf([&] {
    std::istringstream in(text);
    ReadMsIlc(in, "walk.txt");
  });
}

// Counts data lines whose second tab-separated field is type, as `grep -c` would: an oracle
// independent of the reader.
std::size_t CountType(const std::filesystem::path& path, const std::string& type) {
  std::ifstream in(path);
  std::string line;
  std::size_t count = 0;
  const std::string needle = "\t" + type + "\t";
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#' && line.find(needle) != std::string::npos) ++count;
  }
  return count;
}

TEST(MsIlc, QuirksFixture) {
  const SensorLog log = ReadMsIlc(FixturePath("msilc/quirks.txt"));
  EXPECT_EQ(log.format, LogFormat::kMsIlc);
  EXPECT_DOUBLE_EQ(log.t0_unix_s, 1574155836.833);  // first data line (a TYPE_DIST1)
  ASSERT_EQ(log.accel.size(), 3u);
  EXPECT_DOUBLE_EQ(log.accel[0].t_s, 0.127);
  EXPECT_EQ(log.accel[0].value.x(), -0.54826355);
  EXPECT_EQ(log.accel[0].value.z(), 6.793915);
  EXPECT_DOUBLE_EQ(log.accel[1].t_s, 0.147);  // trailing tabs ignored
  EXPECT_DOUBLE_EQ(log.accel[2].t_s, 0.167);
  ASSERT_EQ(log.gyro.size(), 2u);
  ASSERT_EQ(log.mag.size(), 1u);
  EXPECT_EQ(log.mag[0].value.y(), -28.674316);
  ASSERT_EQ(log.rotation_vector.size(), 1u);
  EXPECT_EQ(log.rotation_vector[0].value.z(), 0.92806715);

  ASSERT_EQ(log.wifi.size(), 2u);
  const WifiScan& scan = log.wifi[0];
  EXPECT_DOUBLE_EQ(scan.t_s, 1.908);
  ASSERT_EQ(scan.observations.size(), 3u);
  EXPECT_EQ(scan.observations[0].ssid, "");
  EXPECT_EQ(scan.observations[0].bssid, "04:40:a9:a1:89:c1");
  EXPECT_EQ(scan.observations[0].rssi_dbm, -48.0);
  EXPECT_EQ(scan.observations[0].freq_mhz, 5745.0);
  EXPECT_DOUBLE_EQ(scan.observations[0].age_s, 0.768);
  EXPECT_EQ(scan.observations[1].ssid, "JOY CITY");
  EXPECT_EQ(scan.observations[1].bssid, "04:40:a9:a1:89:c0");  // upper case normalised
  // The BSSID listed twice: the entry seen most recently wins.
  EXPECT_EQ(scan.observations[2].bssid, "54:e0:61:da:09:c9");
  EXPECT_EQ(scan.observations[2].rssi_dbm, -78.0);
  EXPECT_EQ(scan.observations[2].freq_mhz, 2452.0);
  EXPECT_DOUBLE_EQ(scan.observations[2].age_s, 1.386);
  EXPECT_DOUBLE_EQ(log.wifi[1].t_s, 3.917);
  EXPECT_EQ(log.wifi[1].observations.size(), 1u);

  ASSERT_EQ(log.truth.size(), 2u);
  EXPECT_DOUBLE_EQ(log.truth[0].t_s, 0.004);
  EXPECT_EQ(log.truth[0].x_m, 194.5006);
  EXPECT_EQ(log.truth[0].y_m, 132.44722);
  EXPECT_TRUE(log.truth[0].has_floor);
  EXPECT_EQ(log.truth[0].floor, -1);  // FloorName B1
  // The last waypoint is older than the last sensor rows, as in every real file: streams are
  // independent, so it is kept.
  EXPECT_DOUBLE_EQ(log.truth[1].t_s, 9.625);

  const auto& skipped = log.report.skipped;
  EXPECT_EQ(skipped.at("TYPE_DIST1"), 1u);
  EXPECT_EQ(skipped.at("TYPE_DIST2"), 1u);
  EXPECT_EQ(skipped.at("TYPE_SENSOR_MAGNETIC_FIELD_ACCURACY_CHANGED"), 1u);
  EXPECT_EQ(skipped.at("TYPE_ACCELEROMETER_UNCALIBRATED"), 1u);
  EXPECT_EQ(skipped.at("TYPE_BLUE"), 1u);
  EXPECT_EQ(skipped.at("TYPE_BLU4"), 1u);
  EXPECT_EQ(skipped.at("TYPE_BEACON"), 1u);
  EXPECT_EQ(skipped.at("TYPE_FUTURE_SENSOR"), 1u);
  EXPECT_EQ(skipped.at("blank line"), 1u);
  EXPECT_EQ(skipped.at("out-of-order accel"), 1u);
  EXPECT_EQ(skipped.at("duplicate-time gyro"), 1u);
  EXPECT_EQ(skipped.at("duplicate bssid in wifi scan"), 1u);
  EXPECT_EQ(skipped.at("out-of-order wifi"), 1u);
  EXPECT_EQ(log.report.SkippedTotal(), 13u);
  EXPECT_EQ(log.report.records, 13u);
  EXPECT_EQ(log.report.lines, 31u);
  ASSERT_GE(log.report.warnings.size(), 1u);
  EXPECT_NE(log.report.warnings[0].find("quirks.txt:15: out-of-order accel"), std::string::npos);

  EXPECT_EQ(log.metadata.at("phone"), "OPPO PBCM10");
  EXPECT_EQ(log.metadata.at("floor"), "B1");
  EXPECT_EQ(log.metadata.at("site"), "Test Mall");
  EXPECT_EQ(log.metadata.at("start_unix_ms"), "1574155836828");
  EXPECT_EQ(log.metadata.at("end_unix_ms"), "1574155846776");
  EXPECT_EQ(log.metadata.at("msilc.APILevel"), "27");
  EXPECT_EQ(log.metadata.at("msilc.sensor.1.name"), "BMI160 Accelerometer");
  EXPECT_EQ(log.metadata.at("msilc.sensor.1.maximumRange"), "39.22661");
}

TEST(MsIlc, RealWalkFixture) {
  const auto path = FixturePath("msilc/5dd3bbcc44333f00067aa7fc.txt");
  const SensorLog log = ReadMsIlc(path);
  EXPECT_DOUBLE_EQ(log.t0_unix_s, 1574155836.833);
  EXPECT_EQ(log.accel.size(), CountType(path, "TYPE_ACCELEROMETER"));
  EXPECT_EQ(log.accel.size(), 497u);
  EXPECT_EQ(log.gyro.size(), 497u);
  EXPECT_EQ(log.mag.size(), 497u);
  EXPECT_EQ(log.rotation_vector.size(), 497u);
  EXPECT_DOUBLE_EQ(log.accel.front().t_s, 0.127);
  EXPECT_EQ(log.accel.front().value.x(), -0.54826355);
  EXPECT_DOUBLE_EQ(log.accel.back().t_s, 9.920);
  EXPECT_EQ(log.accel.back().value.z(), 8.664383);
  ASSERT_EQ(log.truth.size(), 2u);
  EXPECT_EQ(log.truth.back().x_m, 184.97684);
  EXPECT_EQ(log.truth.back().floor, 4);
  ASSERT_EQ(log.wifi.size(), 5u);
  std::size_t observations = 0;
  for (const WifiScan& scan : log.wifi) observations += scan.observations.size();
  EXPECT_EQ(observations, CountType(path, "TYPE_WIFI"));  // no duplicates in this walk
  EXPECT_EQ(log.report.skipped.at("TYPE_GYROSCOPE_UNCALIBRATED"), 497u);
  EXPECT_EQ(log.report.lines, 3991u);
  EXPECT_EQ(log.metadata.at("phone"), "OPPO PBCM10");
}

// The rotation vector is documented (sensor_log.h) as body -> world (east, north, up). Check it
// on the real walk: rotated into the world frame, the mean specific force must point up with
// ~g (the phone is carried flat, walking adds zero-mean accelerations), and the mean magnetic
// field must point north and down (Hangzhou, 30°N: IGRF horizontal ~34 µT north, vertical
// ~35 µT down; indoors the steel of the mall distorts it, hence the loose bounds).
TEST(MsIlc, RotationVectorIsBodyToEastNorthUp) {
  const SensorLog log = ReadMsIlc(FixturePath("msilc/5dd3bbcc44333f00067aa7fc.txt"));
  ASSERT_EQ(log.rotation_vector.size(), log.accel.size());
  ASSERT_EQ(log.mag.size(), log.accel.size());
  Eigen::Vector3d accel_world = Eigen::Vector3d::Zero(), mag_world = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < log.accel.size(); ++i) {
    ASSERT_EQ(log.rotation_vector[i].t_s, log.accel[i].t_s);
    const Eigen::Vector3d& v = log.rotation_vector[i].value;
    const Eigen::Quaterniond q_world_body(std::sqrt(std::max(0.0, 1.0 - v.squaredNorm())), v.x(),
                                          v.y(), v.z());
    accel_world += q_world_body * log.accel[i].value;
    mag_world += q_world_body * log.mag[i].value;
  }
  accel_world /= static_cast<double>(log.accel.size());
  mag_world /= static_cast<double>(log.accel.size());
  EXPECT_NEAR(accel_world.x(), 0.0, 0.3);   // measured: -0.003
  EXPECT_NEAR(accel_world.y(), 0.0, 0.3);   // 0.082
  EXPECT_NEAR(accel_world.z(), 9.81, 0.5);  // 10.045
  EXPECT_NEAR(mag_world.x(), 0.0, 5.0);     // 0.78 µT east
  EXPECT_GT(mag_world.y(), 20.0);           // 29.1 µT north
  EXPECT_LT(mag_world.z(), -10.0);          // -21.1 µT up
}

TEST(MsIlc, AllRealWalks) {
  APMAP_REQUIRE_SHARED_DATA("msilc-site2-f4/path_data_files");
  std::size_t files = 0, accel = 0, gyro = 0, mag = 0, rotation = 0, truth = 0, scans = 0,
              observations = 0, duplicates = 0;
  for (const auto& entry : std::filesystem::directory_iterator(
           apmap::testing::SharedDataPath("msilc-site2-f4/path_data_files"))) {
    if (entry.path().extension() != ".txt") continue;
    SCOPED_TRACE(entry.path().string());
    const SensorLog log = ReadMsIlc(entry.path());
    ++files;
    EXPECT_EQ(log.accel.size(), CountType(entry.path(), "TYPE_ACCELEROMETER"));
    EXPECT_EQ(log.truth.size(), CountType(entry.path(), "TYPE_WAYPOINT"));
    std::size_t file_observations = 0;
    for (const WifiScan& scan : log.wifi) file_observations += scan.observations.size();
    const auto dup = log.report.skipped.find("duplicate bssid in wifi scan");
    const std::size_t file_duplicates = dup == log.report.skipped.end() ? 0 : dup->second;
    EXPECT_EQ(file_observations + file_duplicates, CountType(entry.path(), "TYPE_WIFI"));
    // The sensor streams of the real files are in strict time order: nothing dropped.
    EXPECT_EQ(log.report.skipped.count("out-of-order accel"), 0u);
    EXPECT_EQ(log.report.skipped.count("duplicate-time gyro"), 0u);
    EXPECT_EQ(log.metadata.at("floor"), "F4");
    EXPECT_NEAR(log.t0_unix_s * 1000.0, std::stod(log.metadata.at("start_unix_ms")), 20.0);
    accel += log.accel.size();
    gyro += log.gyro.size();
    mag += log.mag.size();
    rotation += log.rotation_vector.size();
    truth += log.truth.size();
    scans += log.wifi.size();
    observations += file_observations;
    duplicates += file_duplicates;
  }
  // Totals over the 18 files from `cut -f2 | sort | uniq -c` and a per-file count of distinct
  // TYPE_WIFI record times.
  EXPECT_EQ(files, 18u);
  EXPECT_EQ(accel, 31685u);
  EXPECT_EQ(gyro, 31685u);
  EXPECT_EQ(mag, 31685u);
  EXPECT_EQ(rotation, 31685u);
  EXPECT_EQ(truth, 131u);
  EXPECT_EQ(scans, 273u);
  EXPECT_EQ(observations + duplicates, 79223u);
  EXPECT_EQ(duplicates, 78u);
}

TEST(MsIlc, Errors) {
  const std::string ok = "1574155836960\tTYPE_ACCELEROMETER\t-0.5\t-1.2\t6.7\t2\n";
  EXPECT_EQ(ErrorOf(""), "walk.txt: empty file");
  EXPECT_EQ(ErrorOf("#\tstartTime:1574155836828\n"),
            "walk.txt: MS ILC path file without data records");
  EXPECT_EQ(ErrorOf(ok + "1574155836980\tTYPE_ACCELEROMETER\t-0.5\tx1\t6.7\t2\n"),
            "walk.txt:2: y: not a finite number: 'x1'");
  EXPECT_EQ(ErrorOf(ok + "1574155836980\tTYPE_GYROSCOPE\t-0.5\tNaN\t6.7\t2\n"),
            "walk.txt:2: y: not a finite number: 'NaN'");
  EXPECT_EQ(ErrorOf(ok + ok + "1574155836980\tTYPE_MAGNETIC_FIELD\t-0.5\t1.0\n"),
            "walk.txt:3: TYPE_MAGNETIC_FIELD: expected 5 fields (time, type, x, y, z, accuracy), "
            "found 4");
  EXPECT_EQ(ErrorOf(ok + "15741558369.80\tTYPE_ACCELEROMETER\t-0.5\t1\t6.7\t2\n"),
            "walk.txt:2: timestamp (Unix ms): not an integer: '15741558369.80'");
  EXPECT_EQ(ErrorOf(ok + "1574155836980\n"),
            "walk.txt:2: expected a record type after the timestamp");
  EXPECT_EQ(
      ErrorOf(ok + "1574155838741\tTYPE_WIFI\tJOY\t04:40:a9:a1:89\t-49\t5745\t1574155837972\n"),
      "walk.txt:2: TYPE_WIFI: bssid is not a MAC address: '04:40:a9:a1:89'");
  EXPECT_EQ(ErrorOf(ok + "1574155838741\tTYPE_WIFI\tJOY\t04:40:a9:a1:89:c0\t-49\t5745\n"),
            "walk.txt:2: TYPE_WIFI: expected 7 fields (time, type, ssid, bssid, rssi, frequency, "
            "last-seen ms), found 6");
  EXPECT_EQ(ErrorOf("1574155836833\tTYPE_DIST1\t1\t2\t3\n"),
            "walk.txt: no sensor samples or WiFi scans in this ms-ilc log (skipped: "
            "TYPE_DIST1=1)");
}

TEST(MsIlc, SsidWithTabIsJoinedBack) {
  std::istringstream in(
      "1574155838741\tTYPE_WIFI\tMy\tNet\t04:40:a9:a1:89:c0\t-49\t5745\t1574155837972\t\n");
  const SensorLog log = ReadMsIlc(in, "tab.txt");
  ASSERT_EQ(log.wifi.size(), 1u);
  EXPECT_EQ(log.wifi[0].observations[0].ssid, "My\tNet");
  EXPECT_EQ(log.wifi[0].observations[0].rssi_dbm, -49.0);
}

TEST(MsIlc, FloorNames) {
  int floor = 0;
  EXPECT_TRUE(ParseMsIlcFloorName("F4", floor));
  EXPECT_EQ(floor, 4);
  EXPECT_TRUE(ParseMsIlcFloorName("B2", floor));
  EXPECT_EQ(floor, -2);
  EXPECT_TRUE(ParseMsIlcFloorName("3F", floor));
  EXPECT_EQ(floor, 3);
  EXPECT_FALSE(ParseMsIlcFloorName("L1", floor));
  EXPECT_FALSE(ParseMsIlcFloorName("F", floor));
  EXPECT_FALSE(ParseMsIlcFloorName("F-1", floor));
}

}  // namespace
}  // namespace apmap::formats
