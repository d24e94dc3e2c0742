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
  EXPECT_FALSE(est.ok);  // 3 places < min_points: no position (a flat profile's corner)
  EXPECT_TRUE(est.ill_conditioned);
  EXPECT_EQ(est.reason, "too few distinct positions");
  EXPECT_FALSE(EstimateJoint(std::span<const Measurement>{}, JointSettings{}).ok);
}

// The coarse-to-fine profile grid finds the same cell as the dense one and nearly the same
// region on scenes inside, at the edge of and outside the sampled area.
TEST(JointEstimator, CoarseToFineProfileMatchesDense) {
  const Scene scenes[] = {{14.0, 9.0, {-42.0, 2.7}, 3.0},
                          {30.5, 10.0, {-50.0, 2.2}, 4.0},
                          {-12.0, 25.0, {-35.0, 3.0}, 4.0}};
  unsigned seed = 40;
  for (const Scene& scene : scenes) {
    const auto meas = BoxMeasurements(scene, 0, 30, 0, 20, 400, ++seed);
    JointSettings dense;
    dense.coarse_factor = 1;
    const JointSettings fast;  // defaults: coarse-to-fine
    const JointEstimate a = EstimateJoint(meas, dense), b = EstimateJoint(meas, fast);
    ASSERT_TRUE(a.ok && b.ok);
    EXPECT_DOUBLE_EQ(a.grid_x_m, b.grid_x_m) << scene.ap_x_m;
    EXPECT_DOUBLE_EQ(a.grid_y_m, b.grid_y_m) << scene.ap_x_m;
    EXPECT_NEAR(a.x_m, b.x_m, 1e-6);
    EXPECT_NEAR(a.a_m2, b.a_m2, 0.05 * a.a_m2 + 0.25);
    EXPECT_NEAR(a.area95_m2, b.area95_m2, 0.05 * a.area95_m2 + 0.25);
  }
}

// A site prior on C pulls an AP whose distance the data cannot fix (one-sided, far outside)
// towards the distance implied by that C, and leaves a well-determined AP where it was.
TEST(JointEstimator, PriorOnCDecidesOnlyWhatTheDataCannot) {
  Scene inside{14.0, 9.0, {-42.0, 2.7}, 2.0};
  auto meas = BoxMeasurements(inside, 0, 30, 0, 20, 600, 51);
  JointSettings s;
  const JointEstimate free_fit = EstimateJoint(meas, s);
  s.c_prior_dbm = -42.0;
  s.c_prior_std_db = 3.0;
  const JointEstimate with_prior = EstimateJoint(meas, s);
  ASSERT_TRUE(free_fit.ok && with_prior.ok);
  EXPECT_LT(std::hypot(free_fit.x_m - with_prior.x_m, free_fit.y_m - with_prior.y_m), 0.2);
  // A wrong prior on a well-determined AP moves C, not the position.
  s.c_prior_dbm = -52.0;
  const JointEstimate wrong = EstimateJoint(meas, s);
  EXPECT_LT(std::hypot(wrong.x_m - 14.0, wrong.y_m - 9.0), 0.6);

  // 15 m outside a walked box, heard from one side: C and the distance trade off.
  Scene outside{45.0, 10.0, {-40.0, 2.5}, 4.0};
  auto far = BoxMeasurements(outside, 0, 30, 0, 20, 400, 52);
  JointSettings t;
  t.near_window_db = 0.0;  // every reading is model-consistent here (no sensitivity floor)
  const JointEstimate alone = EstimateJoint(far, t);
  t.c_prior_dbm = -40.0;
  t.c_prior_std_db = 3.0;
  const JointEstimate helped = EstimateJoint(far, t);
  ASSERT_TRUE(alone.ok && helped.ok);
  const double err_alone = std::hypot(alone.x_m - 45.0, alone.y_m - 10.0);
  const double err_helped = std::hypot(helped.x_m - 45.0, helped.y_m - 10.0);
  RecordProperty("outside_error_alone_m", std::to_string(err_alone));
  RecordProperty("outside_error_with_prior_m", std::to_string(err_helped));
  EXPECT_LT(err_helped, err_alone);  // achieved 4.8 m against 5.5 m
}

// A dual-band AP: two BSSIDs, one position, each band with its own (C, n). Fitted together
// they share the position and keep their own path loss.
TEST(JointEstimator, GroupsShareThePositionNotThePathLoss) {
  const Scene band24{12.0, 8.0, {-38.0, 2.4}, 3.0}, band5{12.0, 8.0, {-47.0, 3.0}, 3.0};
  const auto a = BoxMeasurements(band24, 0, 30, 0, 20, 150, 61);
  const auto b = BoxMeasurements(band5, 0, 30, 0, 20, 150, 62);
  JointSettings s;
  s.height_offset_m = 0.0;
  s.near_window_db = 0.0;
  const std::vector<Reading> ra = ToReadings(a), rb = ToReadings(b);
  const JointGroup groups[] = {{ra}, {rb}};
  const JointEstimate both = EstimateJoint(groups, s);
  const JointEstimate only_a = EstimateJoint(a, s), only_b = EstimateJoint(b, s);
  ASSERT_TRUE(both.ok && only_a.ok && only_b.ok);
  EXPECT_FALSE(both.ill_conditioned) << both.reason;
  ASSERT_EQ(both.group_c_dbm.size(), 2u);
  EXPECT_NEAR(both.group_c_dbm[0], -38.0, 2.0);
  EXPECT_NEAR(both.group_c_dbm[1], -47.0, 2.0);
  EXPECT_NEAR(both.group_n[0], 2.4, 0.25);
  EXPECT_NEAR(both.group_n[1], 3.0, 0.25);
  EXPECT_EQ(both.c_dbm, both.group_c_dbm[0]);
  const double err_both = std::hypot(both.x_m - 12.0, both.y_m - 8.0);
  EXPECT_LT(err_both, 0.5);
  EXPECT_LT(both.position_std_m, std::min(only_a.position_std_m, only_b.position_std_m));
  // A second group with too few positions is left out, not fitted on nothing.
  const auto tiny = BoxMeasurements(band5, 0, 30, 0, 20, 2, 63);
  const std::vector<Reading> rtiny = ToReadings(tiny);
  const JointGroup with_tiny[] = {{ra}, {rtiny}};
  const JointEstimate left_out = EstimateJoint(with_tiny, s);
  ASSERT_TRUE(left_out.ok);
  EXPECT_TRUE(std::isnan(left_out.group_c_dbm[1]));
  EXPECT_NEAR(left_out.x_m, only_a.x_m, 1e-9);
}

// The tabulated miss log-likelihood against the formula it tabulates.
TEST(JointEstimator, MissModelTableMatchesFormula) {
  const joint::MissModel model(-90.0, 4.0, 0.1);
  double worst = 0.0;
  for (double z = -12.0; z <= 12.0; z += 0.0037) {
    const double exact = std::log(0.1 + 0.9 * 0.5 * std::erfc(-z / std::sqrt(2.0)));
    worst = std::max(worst, std::abs(model.LogP(z) - exact));
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_NEAR(model.LogP(-1e9), std::log(0.1), 1e-9);
  EXPECT_NEAR(model.LogP(1e9), 0.0, 1e-12);
  EXPECT_NEAR(model.LogP(std::nan("")), std::log(0.1), 1e-9);  // NaN: the conservative end
}

TEST(JointEstimator, InvalidSettingsThrow) {
  JointSettings s;
  s.n_min = 7.0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
}

// A group's own prior standard deviation overrides the settings' (merged units: each BSSID's
// band has its own site prior, or none).
TEST(JointEstimator, GroupPriorStdIsItsOwn) {
  auto meas = BoxMeasurements(Scene{14.0, 9.0, {-42.0, 2.7}, 3.0}, 0, 30, 0, 20, 400, 31);
  JointSettings s;
  const std::vector<Reading> readings = ToReadings(meas);
  const JointGroup tight{readings, {}, -20.0, 0.01};
  const JointEstimate pinned = EstimateJoint(std::span<const JointGroup>(&tight, 1), s);
  ASSERT_TRUE(pinned.ok) << pinned.reason;
  EXPECT_NEAR(pinned.c_dbm, -20.0, 0.1);
  const JointGroup loose{readings, {}, -20.0};  // the settings' 5 dB: the data win
  const JointEstimate free = EstimateJoint(std::span<const JointGroup>(&loose, 1), s);
  ASSERT_TRUE(free.ok) << free.reason;
  EXPECT_LT(free.c_dbm, -35.0);
}

// A loud AP (C = −30 dBm, n = 3.75) in a corner of a sparsely walked box: only a handful of
// bins lie within the 20 dB near window, so the min_points strongest are kept for the fit.
TEST(JointEstimator, NearWindowKeepsAtLeastMinPointsBins) {
  auto meas = BoxMeasurements(Scene{5.0, 3.0}, 0, 40, 0, 30, 150, 11);
  const JointEstimate est = EstimateJoint(meas, JointSettings{});
  ASSERT_TRUE(est.ok) << est.reason;
  EXPECT_GE(est.points, JointSettings{}.min_points);
  EXPECT_LT(std::hypot(est.x_m - 5.0, est.y_m - 3.0), 3.0);
}

}  // namespace
}  // namespace apmap::locate
