// formats/imu/imu_rate_input.h on the committed fixtures: a phone log, plain text, and refusals.
#include "apmap/formats/imu/imu_rate_input.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "apmap/formats/text/parse_error.h"
#include "test_data.h"

namespace apmap::formats {
namespace {

using ::apmap::testing::FixturePath;

std::string MessageOf(const std::filesystem::path& path, const RateInputOptions& options) {
  try {
    (void)ReadRateInput(path, options);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

// The MS ILC excerpt: 2245 gyroscope samples at a mean 50.3 Hz, all three axes.
TEST(ReadRateInput, PhoneLogAllAxes) {
  const RateInput in = ReadRateInput(FixturePath("msilc/5dd3a33227889b0006b76d2d_excerpt.txt"), {});
  EXPECT_TRUE(in.from_log);
  ASSERT_EQ(in.axes.size(), 3u);
  EXPECT_EQ(in.axis_names, (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_EQ(in.axes[0].size(), 2245u);
  EXPECT_NEAR(in.sampling.mean_rate_hz, 50.3, 0.05);
  EXPECT_DOUBLE_EQ(in.tau0_s, in.sampling.mean_period_s);
}

TEST(ReadRateInput, PhoneLogOneAxisAtAGivenRate) {
  RateInputOptions options;
  options.sensor = RateSensor::kAccelerometer;
  options.axis = 1;
  options.rate_hz = 50.0;
  const RateInput in =
      ReadRateInput(FixturePath("msilc/5dd3a33227889b0006b76d2d_excerpt.txt"), options);
  ASSERT_EQ(in.axes.size(), 1u);
  EXPECT_EQ(in.axis_names[0], "y");
  EXPECT_DOUBLE_EQ(in.tau0_s, 0.02);
}

// NBS14 (10 phase points): 9 frequency values after a comment line, uniform at the given rate.
TEST(ReadRateInput, PlainTextAtTheGivenRate) {
  RateInputOptions options;
  options.rate_hz = 2.0;
  options.axis = 2;
  const RateInput in = ReadRateInput(FixturePath("imu/nbs14_10.txt"), options);
  EXPECT_FALSE(in.from_log);
  ASSERT_EQ(in.axes.size(), 1u);
  EXPECT_EQ(in.axes[0].size(), 9u);
  EXPECT_EQ(in.axes[0][0], 892.0);
  EXPECT_EQ(in.axis_names[0], "z");
  EXPECT_DOUBLE_EQ(in.tau0_s, 0.5);
  EXPECT_DOUBLE_EQ(in.sampling.duration_s, 4.5);
  EXPECT_TRUE(in.sampling.usable);
}

TEST(ReadRateInput, PlainTextNeedsARate) {
  EXPECT_NE(MessageOf(FixturePath("imu/nbs14_10.txt"), {}).find("give --rate HZ"),
            std::string::npos);
}

// backwards.csv: one gyro sample older than its predecessor, dropped by the reader.
TEST(ReadRateInput, RefusesAStreamWithTimeGoingBackwards) {
  EXPECT_EQ(MessageOf(FixturePath("imu/backwards.csv"), {}),
            FixturePath("imu/backwards.csv").string() +
                ": time goes backwards or repeats in the gyro stream (1 samples: out-of-order "
                "gyro)");
  // The accelerometer stream of the same file is not affected (and has no samples).
  RateInputOptions accel;
  accel.sensor = RateSensor::kAccelerometer;
  EXPECT_NE(MessageOf(FixturePath("imu/backwards.csv"), accel).find("only 0 accel samples"),
            std::string::npos);
}

TEST(ReadRateInput, RefusesFewerThanThreeSamples) {
  RateInputOptions options;
  options.rate_hz = 1.0;
  EXPECT_EQ(MessageOf(FixturePath("imu/short.txt"), options),
            FixturePath("imu/short.txt").string() + ": only 2 samples (need at least 3)");
}

TEST(IsPhoneLog, FromTheFirstNonBlankLine) {
  const auto dir = std::filesystem::path(::testing::TempDir());
  const auto bom_native = dir / "apmap_is_phone_log_bom.csv";
  std::ofstream(bom_native) << "\xEF\xBB\xBF\r\n  \nt_s,sensor,x,y,z\r\n0,gyro,0,0,0\n";
  EXPECT_TRUE(IsPhoneLog(bom_native));
  const auto empty = dir / "apmap_is_phone_log_empty.txt";
  std::ofstream(empty) << "\n\n";
  EXPECT_FALSE(IsPhoneLog(empty));
  EXPECT_FALSE(IsPhoneLog(FixturePath("imu/nbs14_10.txt")));
  EXPECT_THROW(IsPhoneLog(dir / "no_such_file.txt"), ParseError);
}

}  // namespace
}  // namespace apmap::formats
