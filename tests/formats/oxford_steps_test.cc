#include "apmap/formats/logs/oxford_steps.h"

#include <gtest/gtest.h>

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
    ReadOxfordSteps(in, "walk.csv");
  });
}

std::size_t CountLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::size_t count = 0;
  while (std::getline(in, line)) ++count;
  return count;
}

TEST(OxfordSteps, ExcerptFixture) {
  const SensorLog log =
      ReadOxfordSteps(FixturePath("oxford/user1_hand_1506421989895_first600.csv"));
  EXPECT_EQ(log.format, LogFormat::kOxfordSteps);
  EXPECT_FALSE(log.HasAbsoluteTime());
  EXPECT_EQ(log.metadata.at("file_start_unix_ms"), "1506421989895");
  // Row 1 is 0.0,0.0,0.0 (accelerometer not started yet): dropped, counted.
  EXPECT_EQ(log.report.skipped.at("all-zero accel (sensor not started)"), 1u);
  ASSERT_EQ(log.accel.size(), 599u);
  EXPECT_NEAR(log.accel.front().t_s, 0.009991667, 1e-12);  // t_s = 0 at the first row
  EXPECT_EQ(log.accel.front().value, Eigen::Vector3d(0.48243165, 2.4528596, 4.9643774));
  EXPECT_NEAR(log.accel.back().t_s, 5.979962446, 1e-12);
  EXPECT_EQ(log.accel.back().value, Eigen::Vector3d(-0.60573304, 3.5206735, 9.913192));
  // First row, 17 rows where a count changed (awk), and the last row.
  ASSERT_EQ(log.step_truth.size(), 19u);
  EXPECT_EQ(log.step_truth[0].t_s, 0.0);
  EXPECT_EQ(log.step_truth[0].steps_ground_truth, 0);
  EXPECT_NEAR(log.step_truth[1].t_s, 0.430417656, 1e-12);  // row 44: first ground-truth step
  EXPECT_EQ(log.step_truth[1].steps_ground_truth, 1);
  EXPECT_EQ(log.step_truth[1].steps_reference_algorithm, 0);
  EXPECT_EQ(log.step_truth.back().steps_ground_truth, 9);
  EXPECT_EQ(log.step_truth.back().steps_reference_algorithm, 8);
  EXPECT_NEAR(log.step_truth.back().t_s, 5.979962446, 1e-12);
  EXPECT_EQ(log.report.lines, 600u);
  EXPECT_EQ(log.metadata.at("steps_hw_counter_final"), "0");
}

TEST(OxfordSteps, RealValidationWalks) {
  APMAP_REQUIRE_SHARED_DATA("oxford-steps/validation");
  // Final cumulative counts (ground truth, algorithm): the last row of each file; rows whose
  // t_ns repeats the previous row's (found with awk): dropped as duplicate-time.
  const std::vector<std::tuple<std::string, long, long, std::size_t>> walks = {
      {"user1_armband_1506423438471.csv", 335, 316, 1},
      {"user1_backpocket_1506422470497.csv", 343, 501, 0},
      {"user1_bag_1506423095164.csv", 346, 321, 0},
      {"user1_frontpocket_1506422223341.csv", 327, 338, 0},
      {"user1_hand_1506421989895.csv", 326, 311, 0},
      {"user1_neckpouch_1506422851785.csv", 346, 344, 2}};
  for (const auto& [file, truth, algorithm, repeated] : walks) {
    SCOPED_TRACE(file);
    const auto path = apmap::testing::SharedDataPath("oxford-steps/validation/" + file);
    const SensorLog log = ReadOxfordSteps(path);
    const auto zero = log.report.skipped.find("all-zero accel (sensor not started)");
    const std::size_t zeros = zero == log.report.skipped.end() ? 0 : zero->second;
    EXPECT_EQ(zeros, file.rfind("user1_hand", 0) == 0 ? 1u : 0u);
    const auto duplicate = log.report.skipped.find("duplicate-time accel");
    EXPECT_EQ(duplicate == log.report.skipped.end() ? 0u : duplicate->second, repeated);
    EXPECT_EQ(log.accel.size() + zeros + repeated, CountLines(path));
    EXPECT_EQ(log.step_truth.back().steps_ground_truth, truth);
    EXPECT_EQ(log.step_truth.back().steps_reference_algorithm, algorithm);
    // A repeated t_ns drops the row's step entry too (when its counts changed) or nothing.
    EXPECT_GE(log.report.SkippedTotal(), zeros + repeated);
    EXPECT_LE(log.report.SkippedTotal(), zeros + 2 * repeated);
  }
}

TEST(OxfordSteps, Errors) {
  const std::string ok = "1000000000,0.1,0.2,9.8,0,0,0\n";
  EXPECT_EQ(ErrorOf(""), "walk.csv: empty file");
  EXPECT_EQ(ErrorOf(ok + "1010000000,0.1,0.2\n"),
            "walk.csv:2: expected 7 fields (t_ns, ax, ay, az, steps_algo, steps_groundtruth, "
            "steps_hw_counter), found 3");
  EXPECT_EQ(ErrorOf(ok + "1010000000,0.1,abc,9.8,0,0,0\n"),
            "walk.csv:2: ay: not a finite number: 'abc'");
  EXPECT_EQ(ErrorOf(ok + "1010000000,0.1,0.2,NaN,0,0,0\n"),
            "walk.csv:2: az: not a finite number: 'NaN'");
  EXPECT_EQ(ErrorOf(ok + "1.01e9,0.1,0.2,9.8,0,0,0\n"),
            "walk.csv:2: t_ns: not an integer time in ns: '1.01e9'");
  EXPECT_EQ(ErrorOf(ok + "1010000000,0.1,0.2,9.8,0,1.5,0\n"),
            "walk.csv:2: steps_groundtruth: not a step count (integer >= 0): '1.5'");
  EXPECT_EQ(ErrorOf("1000000000,0,0,0,0,0,0\n"),
            "walk.csv: no sensor samples or WiFi scans in this oxford-steps log (skipped: "
            "all-zero accel (sensor not started)=1)");
}

TEST(OxfordSteps, TimeBackwardsAndDecreasingCounts) {
  std::istringstream in(
      "1000000000,0.1,0.2,9.8,0,0,0\n"
      "1010000000,0.1,0.2,9.8,0,1,0\n"
      "1005000000,0.1,0.2,9.8,1,2,0\n"  // older: dropped from accel and steps
      "1020000000,0.1,0.2,9.8,0,0,0\n"  // counts going down: dropped from steps
      "1030000000,0.1,0.2,9.8,1,2,0\n");
  const SensorLog log = ReadOxfordSteps(in, "w.csv");
  EXPECT_EQ(log.accel.size(), 4u);
  EXPECT_EQ(log.report.skipped.at("out-of-order accel"), 1u);
  EXPECT_EQ(log.report.skipped.at("out-of-order steps"), 1u);
  EXPECT_EQ(log.report.skipped.at("decreasing step count"), 1u);
  ASSERT_EQ(log.step_truth.size(), 3u);
  EXPECT_DOUBLE_EQ(log.step_truth[2].t_s, 0.03);
  EXPECT_EQ(log.step_truth[2].steps_ground_truth, 2);
}

}  // namespace
}  // namespace apmap::formats
