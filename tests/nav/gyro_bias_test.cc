#include "apmap/nav/gyro_bias.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

namespace apmap::nav {
namespace {

// 100 Hz samples: still (noise only) for still_s, then walking-like motion.
void Feed(GyroBiasEstimator& est, double still_s, double total_s, const Eigen::Vector3d& bias,
          double gyro_noise, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < static_cast<int>(total_s * 100.0); ++i) {
    const double t = 0.01 * i;
    Eigen::Vector3d w = bias + gyro_noise * Eigen::Vector3d(n(rng), n(rng), n(rng));
    Eigen::Vector3d a(0.0, 0.0, 9.81);
    if (t >= still_s) {
      w += Eigen::Vector3d(0.5 * std::sin(7.0 * t), 0.3 * std::cos(5.0 * t), 0.4);
      a.z() += 2.5 * std::sin(2.0 * 3.14159 * t / 0.55);
    }
    est.AddGyroscope(t, w);
    est.AddAccelerometer(t + 0.003, a);
  }
}

TEST(GyroBias, FindsBiasOfStillStart) {
  GyroBiasEstimator est;
  const Eigen::Vector3d bias(0.01, -0.02, 0.005);
  Feed(est, 3.0, 8.0, bias, 0.004, 7);
  ASSERT_TRUE(est.found());
  EXPECT_FALSE(est.searching());
  // 3 s still = 6 blocks of 0.5 s; the block holding t = 3.0 moves. Mean of ≥ 250 samples
  // of σ = 0.004: standard error 0.00025 rad/s; 5σ tolerance.
  EXPECT_NEAR(est.still_duration_s(), 3.0, 0.51);
  EXPECT_LE(est.still_end_t_s(), 3.0 + 1e-9);
  EXPECT_NEAR((est.bias_radps() - bias).norm(), 0.0, 0.00125);
}

TEST(GyroBias, NoStillPeriodKeepsZero) {
  GyroBiasEstimator est;
  Feed(est, 0.0, 5.0, Eigen::Vector3d(0.01, 0.0, 0.0), 0.004, 3);
  EXPECT_FALSE(est.found());
  EXPECT_EQ(est.bias_radps(), Eigen::Vector3d::Zero());
  EXPECT_FALSE(est.searching());
}

TEST(GyroBias, FixedDurationIgnoresMotionThreshold) {
  GyroBiasSettings s;
  s.mode = GyroBiasSettings::Mode::kFixedDuration;
  s.fixed_duration_s = 1.0;
  GyroBiasEstimator est(s);
  const Eigen::Vector3d bias(0.0, 0.0, 0.03);
  Feed(est, 0.0, 3.0, bias, 0.0, 1);  // moving from the start: mean = bias + motion mean
  EXPECT_TRUE(est.found());
  EXPECT_NEAR(est.still_duration_s(), 1.0, 1e-9);
  EXPECT_NEAR(est.bias_radps().z(), 0.03 + 0.4, 1e-9);  // declared still: motion included
}

TEST(GyroBias, OffModeNeverSearches) {
  GyroBiasSettings s;
  s.mode = GyroBiasSettings::Mode::kOff;
  GyroBiasEstimator est(s);
  Feed(est, 5.0, 6.0, Eigen::Vector3d(0.1, 0.0, 0.0), 0.0, 1);
  EXPECT_FALSE(est.found());
  EXPECT_FALSE(est.searching());
}

TEST(GyroBias, RejectsBadSettings) {
  GyroBiasSettings s;
  s.block_s = 0.0;
  EXPECT_THROW(GyroBiasEstimator{s}, std::invalid_argument);
  s = {};
  s.gyro_std_max_radps = -1.0;
  EXPECT_THROW(GyroBiasEstimator{s}, std::invalid_argument);
}

}  // namespace
}  // namespace apmap::nav
