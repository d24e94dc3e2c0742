#include "apmap/locate/joint_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "scene.h"

namespace apmap::locate {
namespace {

using testing::BoxMeasurements;
using testing::Scene;

// (x, y, C, n) recovered when the AP is inside a well-sampled area (exact positions, 2 dB).
TEST(JointEstimator, RecoversPositionAndPathLoss) {
  Scene scene{14.0, 9.0, {-42.0, 2.7}, 2.0};
  auto meas = BoxMeasurements(scene, 0, 30, 0, 20, 600, 21);
  JointSettings s;
  s.height_offset_m = 0.0;  // the scene has none
  s.near_window_db = 0.0;   // noise is model-consistent at every distance here
  const JointEstimate est = EstimateJoint(meas, s);
  ASSERT_TRUE(est.ok) << est.reason;
  EXPECT_FALSE(est.ill_conditioned) << est.reason;
  EXPECT_LT(std::hypot(est.x_m - 14.0, est.y_m - 9.0), 0.5);
  EXPECT_NEAR(est.c_dbm, -42.0, 1.5);
  EXPECT_NEAR(est.n, 2.7, 0.15);
  EXPECT_NEAR(est.residual_std_db, 2.0, 0.5);  // 0.5 m bins average a few samples' rounding
  EXPECT_GT(est.r95_m, 0.0);
}

TEST(JointEstimator, FarOutsideIsFlaggedNotDiverged) {
  // AP5/AP6-like: 60 m outside a 30 × 20 m walked box, heard from one side only.
  Scene scene{-60.0, 10.0, {-30.0, 3.5}, 4.0};
  auto meas = BoxMeasurements(scene, 0, 30, 0, 20, 300, 22);
  const JointEstimate est = EstimateJoint(meas, JointSettings{});
  ASSERT_TRUE(est.ok);
  // Either it is declared ill-conditioned, or its uncertainty is honest about it.
  if (!est.ill_conditioned) {
    EXPECT_GT(est.position_std_m, 2.0);
  }
  EXPECT_GE(est.n, 1.5);
  EXPECT_LE(est.n, 6.0);
  EXPECT_LE(est.c_dbm, 0.0);
}

TEST(JointEstimator, FewPointsAreIllConditioned) {
  Scene scene{5.0, 5.0};
  auto meas = BoxMeasurements(scene, 0, 10, 0, 10, 3, 23);
  const JointEstimate est = EstimateJoint(meas, JointSettings{});
  EXPECT_TRUE(est.ill_conditioned);
  EXPECT_FALSE(est.reason.empty());
  EXPECT_FALSE(EstimateJoint({}, JointSettings{}).ok);
}

TEST(JointEstimator, InvalidSettingsThrow) {
  JointSettings s;
  s.n_min = 7.0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace apmap::locate
