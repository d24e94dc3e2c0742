#include "apmap/nav/pedestrian_tracker.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "apmap/core/units.h"
#include "synthetic_walk.h"

namespace apmap::nav {
namespace {

using testing::GenerateWalk;
using testing::PhoneMount;
using testing::SquareWalk;
using testing::SyntheticWalk;
using testing::SyntheticWalkSettings;

struct WalkRun {
  Eigen::Vector2d end_m = Eigen::Vector2d::Zero();
  double end_heading_rad = 0.0;
  double max_step_error_m = 0.0;  // max |p̂(i) − p(i)| over the steps
  TrackerStatus status;
};

// Pushes the walk's samples in time order and the true step events at their times.
WalkRun Drive(const SyntheticWalk& walk, TrackerSettings settings, double step_length_m) {
  settings.step_length.model = StepLengthSettings::Model::kConstant;
  settings.step_length.constant_m = step_length_m;
  PedestrianTracker tracker(settings);
  std::size_t next_step = 0;
  WalkRun run;
  for (std::size_t i = 0; i < walk.accel.size(); ++i) {
    tracker.PushGyroscope(walk.gyro[i].t_s, walk.gyro[i].value);
    tracker.PushAccelerometer(walk.accel[i].t_s, walk.accel[i].value);
    while (next_step < walk.step_times_s.size() &&
           walk.step_times_s[next_step] <= walk.accel[i].t_s) {
      StepEvent e;
      e.t_s = walk.step_times_s[next_step];
      const TrajectoryPoint& p = tracker.PushStep(e);
      run.max_step_error_m =
          std::max(run.max_step_error_m, (p.position_m - walk.step_positions_m[next_step]).norm());
      ++next_step;
    }
  }
  run.end_m = tracker.position_m();
  run.end_heading_rad = tracker.heading_rad();
  run.status = tracker.status();
  return run;
}

struct Case {
  PhoneMount mount;
  bool thesis;
};

class SquareWalkTest : public ::testing::TestWithParam<Case> {};

TEST_P(SquareWalkTest, NoiseFreeSquareMatchesTruth) {
  SyntheticWalkSettings ws = SquareWalk(20, GetParam().mount);
  ws.start_m = Eigen::Vector2d(50.0, 50.0);
  ws.start_heading_rad = DegToRad(20.0);
  const SyntheticWalk walk = GenerateWalk(ws);
  TrackerSettings ts = GetParam().thesis ? TrackerSettings::Thesis() : TrackerSettings{};
  ts.start_position_m = ws.start_m;
  ts.start_heading_rad = ws.start_heading_rad;
  const WalkRun run = Drive(walk, ts, ws.step_length_m);
  const double distance = 80 * ws.step_length_m;
  // Requirement: heading error < 1° after the square, position within 1 % of the distance.
  EXPECT_LT(std::abs(WrapAngleRad(run.end_heading_rad - walk.end_heading_rad)), DegToRad(1.0));
  EXPECT_LT(run.max_step_error_m, 0.01 * distance);
  EXPECT_LT((run.end_m - walk.end_m).norm(), 0.01 * distance);
  EXPECT_EQ(run.status.steps, 80);
  EXPECT_FALSE(run.status.gyro_bias_found);  // walking from t = 0
  EXPECT_EQ(run.status.attitude_source, AttitudeSource::kGravityOnly);
}

INSTANTIATE_TEST_SUITE_P(
    Mounts, SquareWalkTest,
    ::testing::Values(Case{PhoneMount::kHandFlat, true}, Case{PhoneMount::kHandFlat, false},
                      Case{PhoneMount::kHandTilted, true}, Case{PhoneMount::kHandTilted, false},
                      Case{PhoneMount::kPocket, true}, Case{PhoneMount::kPocket, false}));

TEST(PedestrianTracker, StillStartRemovesGyroBias) {
  SyntheticWalkSettings ws = SquareWalk(15, PhoneMount::kHandTilted);
  ws.still_s = 3.0;
  ws.gyro_bias_radps = Eigen::Vector3d(0.004, 0.006, 0.008);  // ~0.01 rad/s about the vertical
  ws.gyro_noise_radps = 0.003;
  ws.accel_noise_mps2 = 0.03;
  ws.seed = 42;
  const SyntheticWalk walk = GenerateWalk(ws);
  TrackerSettings ts;
  const WalkRun with_bias = Drive(walk, ts, ws.step_length_m);
  EXPECT_TRUE(with_bias.status.gyro_bias_found);
  EXPECT_NEAR(with_bias.status.still_duration_s, 3.0, 0.51);
  EXPECT_LT((with_bias.status.gyro_bias_radps - ws.gyro_bias_radps).norm(), 0.001);
  ts.gyro_bias.mode = GyroBiasSettings::Mode::kOff;
  const WalkRun without = Drive(walk, ts, ws.step_length_m);
  EXPECT_FALSE(without.status.gyro_bias_found);
  const double err_with = std::abs(WrapAngleRad(with_bias.end_heading_rad - walk.end_heading_rad));
  const double err_without = std::abs(WrapAngleRad(without.end_heading_rad - walk.end_heading_rad));
  // Without the bias: ~0.01 rad/s × 40 s ≈ 23°; with it: noise only.
  EXPECT_LT(err_with, DegToRad(1.5));
  EXPECT_GT(err_without, DegToRad(10.0));
}

TEST(PedestrianTracker, WifiScanBecomesMeasurementsAtLatestPosition) {
  TrackerSettings ts;
  ts.start_position_m = Eigen::Vector2d(10.0, 20.0);
  ts.start_heading_rad = 0.0;
  ts.step_length.constant_m = 0.9;
  PedestrianTracker tracker(ts);
  tracker.PushAccelerometer(0.0, Eigen::Vector3d(0, 0, 9.81));
  tracker.PushGyroscope(0.0, Eigen::Vector3d::Zero());
  StepEvent e;
  for (int k = 1; k <= 10; ++k) {
    e.t_s = 0.5 * k;
    tracker.PushStep(e);
  }
  WifiScan scan;
  scan.t_s = 10.0;
  scan.observations.push_back({"aa:bb:cc:dd:ee:01", "lab", -61.0, 2412.0});
  scan.observations.push_back({"aa:bb:cc:dd:ee:02", "", -75.0, 5180.0});
  std::vector<Measurement> out;
  EXPECT_EQ(tracker.PushWifiScan(scan, &out), 2);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].bssid, "aa:bb:cc:dd:ee:02");
  EXPECT_DOUBLE_EQ(out[1].rssi_dbm, -75.0);
  EXPECT_NEAR(out[0].x_m, 10.0, 1e-9);
  EXPECT_NEAR(out[0].y_m, 29.0, 1e-9);
  // e = −0.2398 + 0.0152·10 + 0.1081·9 (t since the first sample, d from the start).
  EXPECT_NEAR(out[0].e_m, -0.2398 + 0.152 + 0.9729, 1e-9);
  EXPECT_DOUBLE_EQ(out[0].t_s, 10.0);
}

TEST(PedestrianTracker, CachedSightingsArePlacedAtTheirTimeAndCountedOnce) {
  TrackerSettings ts;
  ts.start_position_m = Eigen::Vector2d(10.0, 20.0);
  ts.step_length.constant_m = 1.0;
  ts.max_observation_age_s = 6.0;
  PedestrianTracker tracker(ts);
  tracker.PushAccelerometer(0.0, Eigen::Vector3d(0, 0, 9.81));
  tracker.PushGyroscope(0.0, Eigen::Vector3d::Zero());
  StepEvent e;
  for (int k = 1; k <= 10; ++k) {  // one step per second due north: y = 20 + k at t = k
    e.t_s = 1.0 * k;
    tracker.PushStep(e);
  }
  WifiScan scan;
  scan.t_s = 10.5;
  scan.observations.push_back({"aa:bb:cc:dd:ee:01", "", -61.0, 2412.0, 0.0});   // fresh
  scan.observations.push_back({"aa:bb:cc:dd:ee:02", "", -70.0, 2412.0, 4.0});   // seen at 6.5 s
  scan.observations.push_back({"aa:bb:cc:dd:ee:03", "", -80.0, 2412.0, 10.2});  // too old
  std::vector<Measurement> out;
  EXPECT_EQ(tracker.PushWifiScan(scan, &out), 2);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].y_m, 30.0, 1e-9);
  EXPECT_DOUBLE_EQ(out[1].t_s, 6.5);
  EXPECT_NEAR(out[1].y_m, 26.0, 1e-9);  // after the step at t = 6
  EXPECT_NEAR(out[1].e_m, -0.2398 + 0.0152 * 6.0 + 0.1081 * 6.0, 1e-9);
  // The next scan repeats the cached sighting of ee:02 (same sighting time): skipped.
  scan.t_s = 12.0;
  scan.observations = {{"aa:bb:cc:dd:ee:02", "", -70.0, 2412.0, 5.5}};
  EXPECT_EQ(tracker.PushWifiScan(scan, &out), 0);
  EXPECT_EQ(out.size(), 2u);
  EXPECT_EQ(tracker.status().repeated_observations, 1);
  EXPECT_EQ(tracker.status().stale_observations, 1);
  // A repeat whose t_scan − age differs from the first only by rounding (12.3 − 5.8 is
  // 6.500000000000001 in doubles) is the same sighting too.
  WifiScan again;
  again.t_s = 12.3;
  again.observations = {{"aa:bb:cc:dd:ee:02", "", -70.0, 2412.0, 5.8}};
  EXPECT_EQ(tracker.PushWifiScan(again, &out), 0);
  EXPECT_EQ(tracker.status().repeated_observations, 2);

  // The thesis mode keeps every observation at the position when the scan completed.
  PedestrianTracker thesis([] {
    TrackerSettings t = TrackerSettings::Thesis();
    t.step_length.constant_m = 1.0;
    return t;
  }());
  thesis.PushStep(e);
  std::vector<Measurement> thesis_out;
  EXPECT_EQ(thesis.PushWifiScan(scan, &thesis_out), 1);
  EXPECT_DOUBLE_EQ(thesis_out[0].t_s, 12.0);
  EXPECT_NEAR(thesis_out[0].y_m, 1.0, 1e-9);
}

TEST(PedestrianTracker, StepCallbackSeesEveryStep) {
  PedestrianTracker tracker(TrackerSettings::Thesis());
  int calls = 0;
  double last_y = 0.0;
  tracker.SetStepCallback([&](const TrajectoryPoint& p) {
    ++calls;
    last_y = p.position_m.y();
  });
  StepEvent e;
  for (int k = 0; k < 3; ++k) tracker.PushStep(e);
  EXPECT_EQ(calls, 3);
  EXPECT_NEAR(last_y, 2.7, 1e-12);
}

TEST(PedestrianTracker, StepMeanHeadingAveragesOverTheStep) {
  // Turning at 1 rad/s for 1 s between two step events at t = 0 and t = 1: the latest heading
  // is 1 rad, the mean over the step 0.5 rad (trapezoid of a linear ramp, 101 samples).
  for (StepHeading mode : {StepHeading::kLatest, StepHeading::kStepMean}) {
    TrackerSettings ts;
    ts.step_heading = mode;
    ts.gyro_bias.mode = GyroBiasSettings::Mode::kOff;
    PedestrianTracker tracker(ts);
    StepEvent e;
    tracker.PushAccelerometer(0.0, Eigen::Vector3d(0, 0, 9.81));
    tracker.PushGyroscope(0.0, Eigen::Vector3d(0, 0, 1.0));
    e.t_s = 0.0;
    tracker.PushStep(e);
    for (int i = 1; i <= 100; ++i) tracker.PushGyroscope(0.01 * i, Eigen::Vector3d(0, 0, 1.0));
    e.t_s = 1.0;
    const TrajectoryPoint& p = tracker.PushStep(e);
    EXPECT_NEAR(p.heading_rad, mode == StepHeading::kLatest ? 1.0 : 0.505, 1e-6);
  }
}

TEST(PedestrianTracker, RejectsBadSettings) {
  TrackerSettings ts;
  ts.start_position_m.x() = std::nan("");
  EXPECT_THROW(PedestrianTracker{ts}, std::invalid_argument);
  ts = {};
  ts.orientation.attitude_window_s = 0.0;
  EXPECT_THROW(PedestrianTracker{ts}, std::invalid_argument);
}

}  // namespace
}  // namespace apmap::nav
