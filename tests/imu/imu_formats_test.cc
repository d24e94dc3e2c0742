// The IMU files of the formats layer: plain rate text, imu.yaml round trip, Allan CSV.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "apmap/formats/imu/imu_outputs.h"
#include "apmap/formats/imu/imu_text.h"
#include "apmap/formats/imu/imu_yaml.h"
#include "apmap/formats/text/parse_error.h"

namespace apmap::formats {
namespace {

TEST(RateTextTest, ParsesNumbersCommentsAndBlankLines) {
  const auto v = ParseRateText("\xEF\xBB\xBF# header\n1.5\r\n\n  -2e-3\t\n# x\n7\n", "t");
  EXPECT_EQ(v, (std::vector<double>{1.5, -2e-3, 7.0}));
}

TEST(RateTextTest, ErrorsNameTheLine) {
  try {
    ParseRateText("1\n2\n\nfoo\n", "f.txt");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 4u);
    EXPECT_NE(std::string(e.what()).find("f.txt:4"), std::string::npos);
  }
  EXPECT_THROW(ParseRateText("1\nnan\n", "f"), ParseError);
  EXPECT_THROW(ParseRateText("1\ninf\n", "f"), ParseError);
  EXPECT_THROW(ParseRateText("1 2\n", "f"), ParseError);
  EXPECT_THROW(ParseRateText("1,2\n", "f"), ParseError);
}

TEST(RateTextTest, ChunkedFileReaderCountsLinesAcrossChunks) {
  // > 1 MiB so the streamed reader crosses chunk boundaries; bad value on a known line.
  const auto path = std::filesystem::temp_directory_path() / "apmap_rate_text_test.txt";
  {
    std::ofstream out(path);
    for (int i = 0; i < 200000; ++i) out << (i % 7) * 0.125 << "\n\n";
    out << "oops\n";
  }
  try {
    ReadRateText(path);
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 400001u);
  }
  {
    std::ofstream out(path);
    for (int i = 0; i < 200000; ++i) out << (i % 7) * 0.125 << "\n";
    out << "3.5";  // no final newline
  }
  const auto v = ReadRateText(path);
  ASSERT_EQ(v.size(), 200001u);
  EXPECT_EQ(v[8], 0.125);
  EXPECT_EQ(v.back(), 3.5);
  std::filesystem::remove(path);
}

TEST(ImuYamlTest, RoundTripAndKalibrScalars) {
  ImuYaml y;
  y.update_rate_hz = 200.0;
  y.gyro.present = true;
  y.gyro.noise_density = Eigen::Vector3d(1e-3, 2e-3, 3e-3);
  y.gyro.random_walk = Eigen::Vector3d(1e-5, 2e-5, 3e-5);
  y.gyro.bias_instability = Eigen::Vector3d(4e-4, 5e-4, 6e-4);
  std::stringstream text;
  WriteImuYaml(text, y);
  EXPECT_NE(text.str().find("gyroscope_noise_density: 0.003  # [ rad / s / sqrt(Hz) ]"),
            std::string::npos);
  const ImuYaml back = ParseImuYaml(text, "y");
  EXPECT_TRUE(back.gyro.present);
  EXPECT_FALSE(back.accel.present);
  EXPECT_EQ(back.update_rate_hz, 200.0);
  EXPECT_TRUE(back.gyro.noise_density.isApprox(y.gyro.noise_density, 1e-9));
  EXPECT_TRUE(back.gyro.random_walk.isApprox(y.gyro.random_walk, 1e-9));
  std::istringstream kalibr(
      "accelerometer_noise_density: 0.002 # c\naccelerometer_random_walk: 3e-5\n");
  const ImuYaml k = ParseImuYaml(kalibr, "k");
  EXPECT_TRUE(k.accel.present);
  EXPECT_EQ(k.accel.noise_density, Eigen::Vector3d::Constant(0.002));
}

TEST(ImuYamlTest, BadValuesAreParseErrors) {
  std::istringstream a("gyroscope_noise_density: lots\n");
  EXPECT_THROW(ParseImuYaml(a, "a"), ParseError);
  std::istringstream b("apmap_gyroscope_noise_density_xyz: [1, 2]\n");
  EXPECT_THROW(ParseImuYaml(b, "b"), ParseError);
  std::istringstream c("just text\n");
  EXPECT_THROW(ParseImuYaml(c, "c"), ParseError);
  std::istringstream d("gyroscope_noise_density: -1\n");
  EXPECT_THROW(ParseImuYaml(d, "d"), ParseError);
}

TEST(AllanCsvTest, WritesOneRowPerTau) {
  LabelledAllanCurve c;
  c.axis = "z";
  c.curve.statistic = imu::AllanStatistic::kOadev;
  imu::AllanPoint p;
  p.m = 100;
  p.tau_s = 1.0;
  p.deviation = 0.001;
  p.terms = 359801;
  c.curve.points = {p, p};
  std::ostringstream out;
  WriteAllanCsv(out, {c});
  EXPECT_EQ(out.str().substr(0, out.str().find('\n')),
            "axis,statistic,tau_s,m,deviation,terms,simple_lo,simple_hi,edf,edf_lo,edf_hi");
  EXPECT_NE(out.str().find("z,oadev,1,100,0.001,359801,"), std::string::npos);
}

}  // namespace
}  // namespace apmap::formats
