// Noise read-outs (README check 8), the §4.2.1 conversions (Table 4.1) and calibration
// (§3.2.2/§3.2.3 worked numbers).
#include "apmap/imu/noise_readout.h"

#include <gtest/gtest.h>

#include <cmath>

#include "apmap/core/units.h"
#include "apmap/imu/calibration.h"
#include "apmap/imu/sampling.h"
#include "reference_data.h"
#include "test_data.h"

namespace apmap::imu {
namespace {

NoiseReadout ReadOctaveOadev(const std::vector<double>& y, double tau0) {
  const auto ms =
      AveragingFactors(TauSpacing::kOctave, AllanStatistic::kOadev, std::int64_t(y.size()));
  return ReadNoise(ComputeDeviationOfRate(y, tau0, ms, AllanOptions{}));
}

TEST(NoiseReadoutTest, GeneratedVectorsMatchExpectedJson) {
  // imu_param_expected.json values (README check 8), regenerated vectors (no ../shared needed).
  struct Case {
    std::uint64_t seed;
    double n, k, b0;
    double min, tau_min, n_wls, k_wls, n_line, k_line;
  };
  const Case cases[] = {
      {0x1036, 1e-3, 2e-5, 0.0, 1.6636093893324344e-4, 81.92, 0.00100127263457175,
       2.1681895869417612e-05, 0.0010026881987832055, 2.1865367137907703e-05},
      {0x2003, 2e-3, 3e-5, 9.80665, 2.7492772343042527e-4, 163.84, 0.0020026785234790725,
       2.82753523152609e-05, 0.002000529886429635, 2.8435320058444694e-05},
  };
  for (const Case& c : cases) {
    testing::ReadmeGenerator rng(c.seed);
    std::vector<double> y(360000);
    double b = c.b0;
    for (double& v : y) {
      const double g1 = rng.Gauss(), g2 = rng.Gauss();
      v = b + c.n / std::sqrt(0.01) * g1;
      b += c.k * std::sqrt(0.01) * g2;
    }
    const NoiseReadout r = ReadOctaveOadev(y, 0.01);
    EXPECT_NEAR(r.min_deviation, c.min, c.min * 1e-9);
    EXPECT_DOUBLE_EQ(r.tau_at_min_s, c.tau_min);
    EXPECT_NEAR(r.bias_instability, c.min / 0.6642824702, c.min * 1e-9);
    EXPECT_NEAR(r.wls_white, c.n_wls, 1e-6 * c.n_wls);
    EXPECT_NEAR(r.wls_rate_random_walk, c.k_wls, 1e-6 * c.k_wls);
    EXPECT_NEAR(r.random_walk.value, c.n_line, 1e-9 * c.n_line);
    EXPECT_DOUBLE_EQ(r.random_walk.tau_hi_s, 0.64);
    EXPECT_NEAR(r.rate_random_walk.value, c.k_line, 1e-9 * c.k_line);
    EXPECT_NEAR(r.rate_random_walk.tau_lo_s, 4 * c.tau_min, 1e-9);
    // Against the generator's truth: OADEV at 1 s within ±3.3 % of N.
    EXPECT_NEAR(r.value_at_1s, c.n, 0.033 * c.n);
  }
}

TEST(NoiseReadoutTest, ThesisTable41Conversion) {
  // σ_wn = RW/√δt and σ_bi = √(δt/t)·BI reproduce Table 4.1 from Tables 3.4/3.6 with δt =
  // 0.01 s (100 Hz) — not with the mean sampling periods the thesis reports (207 Hz gyro,
  // 72–75 Hz accelerometer), which would give 0.266 deg/s instead of 0.185 for gyro x.
  const double dt = 0.01;
  EXPECT_NEAR(WhiteSigmaFromRandomWalk(0.0185, dt), 0.185, 5e-4);
  EXPECT_NEAR(WhiteSigmaFromRandomWalk(0.0090, dt), 0.090, 5e-4);
  EXPECT_NEAR(BiasStepSigmaFromInstability(0.0038, 174, dt), 0.288e-4, 0.0005e-4);
  EXPECT_NEAR(BiasStepSigmaFromInstability(0.0053, 98, dt), 0.535e-4, 0.0005e-4);
  EXPECT_NEAR(BiasStepSigmaFromInstability(0.0074, 13, dt), 2.052e-4, 0.0005e-4);
  EXPECT_NEAR(BiasStepSigmaFromInstability(0.0028, 4478, dt), 0.042e-4, 0.0005e-4);
  EXPECT_NEAR(WhiteSigmaFromRandomWalk(0.0185, 1.0 / 207.0), 0.266, 5e-4);
  // Inverses.
  EXPECT_NEAR(RandomWalkFromWhiteSigma(WhiteSigmaFromRandomWalk(0.3, dt), dt), 0.3, 1e-15);
  EXPECT_NEAR(InstabilityFromBiasStepSigma(BiasStepSigmaFromInstability(0.2, 81, dt), 81, dt), 0.2,
              1e-15);
  EXPECT_NEAR(RateRandomWalkFromBiasStepSigma(BiasStepSigmaFromRateRandomWalk(2e-5, dt), dt), 2e-5,
              1e-20);
}

TEST(CalibrationTest, IdleStatisticsAndScaleFactor) {
  // An idle accelerometer log with the thesis Table 3.1 means, ±std alternating.
  std::vector<Vec3Sample> log;
  for (int i = 0; i < 1000; ++i) {
    const double sign = (i % 2 == 0) ? 1.0 : -1.0;
    log.push_back({i * 0.01, Eigen::Vector3d(0.5567 + sign * 0.0320, 0.7582 + sign * 0.0468,
                                             10.1236 + sign * 0.0472)});
  }
  const IdleStatistics s = ComputeIdleStatistics(log, 9.81);
  EXPECT_NEAR(s.mean.z(), 10.1236, 1e-12);
  EXPECT_NEAR(s.std.x(), 0.0320 * std::sqrt(1000.0 / 999.0), 1e-12);
  EXPECT_EQ(s.gravity_axis, 2);
  EXPECT_NEAR(s.gravity_scale, 1.0320, 5e-5);  // §3.2.2: 10.1236/9.81 ≈ 1.0320
  EXPECT_THROW(ComputeIdleStatistics(std::span<const Vec3Sample>(log.data(), 1), 9.81),
               std::invalid_argument);
}

TEST(CalibrationTest, RotationScaleFactor) {
  // 10 turns about x at 1.049 × the commanded 36°/s (§3.2.3: 3778°/3600° ≈ 1.049), plus a bias.
  const Eigen::Vector3d bias(DegToRad(-1.472), DegToRad(2.3168), DegToRad(0.6774));
  std::vector<Vec3Sample> log;
  const double rate = DegToRad(36.0) * 3778.0 / 3600.0;
  for (int i = 0; i <= 10000; ++i) {
    log.push_back({i * 0.01, bias + Eigen::Vector3d(rate, 0.0, 0.0)});
  }
  const RotationCalibration r = CalibrateRotation(log, bias, DegToRad(3600.0));
  EXPECT_EQ(r.axis, 0);
  EXPECT_NEAR(RadToDeg(r.absolute_angle_rad.x()), 3778.0, 1e-6);
  EXPECT_NEAR(r.scale_factor, 1.049, 5e-4);
}

TEST(SamplingTest, MeanRateAndJitter) {
  const std::vector<double> t = {0.0, 0.01, 0.02, 0.04, 0.05};
  const SamplingStats s = ComputeSamplingStats(t);
  EXPECT_TRUE(s.usable);
  EXPECT_DOUBLE_EQ(s.mean_period_s, 0.0125);
  EXPECT_DOUBLE_EQ(s.mean_rate_hz, 80.0);
  EXPECT_NEAR(s.jitter_s, std::sqrt((3 * 0.0025 * 0.0025 + 0.0075 * 0.0075) / 4.0), 1e-15);
  const std::vector<double> back = {0.0, 0.02, 0.01};
  EXPECT_FALSE(ComputeSamplingStats(back).usable);
  EXPECT_EQ(ComputeSamplingStats(back).backwards, 1u);
}

}  // namespace
}  // namespace apmap::imu
