#include "apmap/radio/path_loss.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace apmap::radio {
namespace {

TEST(PathLossModel, TenfoldDistancePer10nDecibels) {
  // 9.1.2: losing 10·n dB multiplies the distance by ten; at −30 dBm the distance is 1 m.
  const PathLossModel model;
  EXPECT_NEAR(model.DistanceFromRssi(-30.0), 1.0, 1e-12);
  EXPECT_NEAR(model.DistanceFromRssi(-30.0 - 37.5), 10.0, 1e-9);
  // The §9.3.2 argument: one dB at −90 dBm moves the ring much further than at −70 dBm
  // (analytic: 2.521 m versus 0.738 m for C = −30, n = 3.75).
  EXPECT_NEAR(model.DistanceFromRssi(-71) - model.DistanceFromRssi(-70), 0.7383, 5e-4);
  EXPECT_NEAR(model.DistanceFromRssi(-91) - model.DistanceFromRssi(-90), 2.5211, 5e-4);
}

TEST(PathLossModel, InverseRoundTrip) {
  const PathLossModel model{-41.0, 2.7};
  for (double d : {0.5, 1.0, 3.0, 17.0, 140.0}) {
    EXPECT_NEAR(model.DistanceFromRssi(model.RssiAtDistance(d)), d, 1e-9 * d);
  }
  EXPECT_DOUBLE_EQ(model.RssiAtDistance(1.0), -41.0);
}

TEST(FitPathLoss, RecoversParametersFromNoisySamples) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> log10_distance(0.0, 1.8);  // 1 to 63 m
  std::normal_distribution<double> shadowing(0.0, 4.0);
  const PathLossModel truth{-34.5, 3.22};  // A_EAST of Table 9.1
  std::vector<double> d, r;
  for (int i = 0; i < 4000; ++i) {
    d.push_back(std::pow(10.0, log10_distance(rng)));
    r.push_back(truth.RssiAtDistance(d.back()) + shadowing(rng));
  }
  const PathLossFit fit = FitPathLoss(d, r);
  ASSERT_TRUE(fit.usable);
  EXPECT_NEAR(fit.model.c_dbm, -34.5, 0.5);  // standard error ≈ 0.13 dB here
  EXPECT_NEAR(fit.model.n, 3.22, 0.05);
  EXPECT_NEAR(fit.residual_std_db, 4.0, 0.15);
  EXPECT_EQ(fit.count, 4000u);
}

TEST(FitPathLoss, DegenerateInputIsUnusableNotAnError) {
  const std::vector<double> d{5.0, 5.0, 5.0, -1.0, std::nan("")};
  const std::vector<double> r{-60.0, -61.0, -59.0, -40.0, -50.0};
  const PathLossFit fit = FitPathLoss(d, r);
  EXPECT_FALSE(fit.usable);
  EXPECT_EQ(fit.count, 3u);
  EXPECT_FALSE(FitPathLoss({}, {}).usable);
}

}  // namespace
}  // namespace apmap::radio
