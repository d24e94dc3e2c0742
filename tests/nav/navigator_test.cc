#include "apmap/nav/navigator.h"

#include <gtest/gtest.h>

#include "apmap/core/sensor_limits.h"
#include "apmap/core/units.h"
#include "apmap/nav/replay.h"
#include "synthetic_walk.h"

namespace apmap::nav {
namespace {

using testing::GenerateWalk;
using testing::PhoneMount;
using testing::SquareWalk;

// The full pipeline (real step detector) on a noisy square walk: the step count may differ
// by a step or two from the truth (detector start-up), so the position tolerance is a few
// steps; the heading must still close the square.
class NavigatorSquare : public ::testing::TestWithParam<PhoneMount> {};

TEST_P(NavigatorSquare, ClosesNoisySquare) {
  testing::SyntheticWalkSettings ws = SquareWalk(20, GetParam());
  ws.start_m = Eigen::Vector2d(5.0, -3.0);
  ws.start_heading_rad = DegToRad(-45.0);
  ws.still_s = 2.0;
  ws.gyro_noise_radps = 0.004;
  ws.accel_noise_mps2 = 0.05;
  ws.gyro_bias_radps = Eigen::Vector3d(0.003, -0.002, 0.004);
  ws.step_length_m = 0.75;
  const testing::SyntheticWalk walk = GenerateWalk(ws);
  NavigatorSettings s;
  s.tracker.start_position_m = ws.start_m;
  s.tracker.start_heading_rad = ws.start_heading_rad;
  s.tracker.step_length.constant_m = ws.step_length_m;
  const ReplayResult r = ReplayNavigator(s, walk.accel, walk.gyro, {});
  EXPECT_NEAR(static_cast<double>(r.status.steps), 80.0, 3.0);
  EXPECT_TRUE(r.status.gyro_bias_found);
  const TimedPosition& end = r.trajectory.back();
  EXPECT_LT((Eigen::Vector2d(end.x_m, end.y_m) - walk.end_m).norm(), 3.0 * ws.step_length_m);
  // Every detected step lies on the truth path within a few steps.
  const TrackEvaluation ev = EvaluateTrack(r.trajectory, [&] {
    std::vector<TimedPosition> t;
    for (const TruthPoint& p : walk.truth) t.push_back({p.t_s, p.x_m, p.y_m});
    return t;
  }());
  EXPECT_LT(ev.max_m, 3.0 * ws.step_length_m);
}

INSTANTIATE_TEST_SUITE_P(Mounts, NavigatorSquare,
                         ::testing::Values(PhoneMount::kHandFlat, PhoneMount::kHandTilted,
                                           PhoneMount::kPocket));

TEST(Navigator, NewPointsMatchCallbackAndState) {
  testing::SyntheticWalkSettings ws;
  ws.segments = {{30, 0.0}};
  const testing::SyntheticWalk walk = GenerateWalk(ws);
  Navigator nav;
  int from_callback = 0;
  nav.SetStepCallback([&](const TrajectoryPoint&) { ++from_callback; });
  int from_poll = 0;
  for (std::size_t i = 0; i < walk.accel.size(); ++i) {
    nav.PushGyroscope(walk.gyro[i].t_s, walk.gyro[i].value);
    const int n = nav.PushAccelerometer(walk.accel[i].t_s, walk.accel[i].value);
    for (int k = 0; k < n; ++k) {
      EXPECT_EQ(nav.NewPoint(k).step_index, from_poll + 1);
      ++from_poll;
    }
  }
  EXPECT_EQ(from_poll, from_callback);
  EXPECT_EQ(nav.step_count(), from_poll);
  EXPECT_NEAR(static_cast<double>(from_poll), 30.0, 2.0);
  // Walking north (heading 0) with the default 0.7 m steps.
  EXPECT_NEAR(nav.position_m().y(), 0.7 * from_poll, 1e-6);
  EXPECT_NEAR(nav.position_m().x(), 0.0, 0.05);
}

// Issue 9: one accelerometer and one gyroscope sample of 1e160 (finite, so a finiteness check
// lets them through) turned the heading into NaN and froze the path; they are now dropped
// and counted, and the walk is exactly the clean one.
TEST(Navigator, ImpossibleSamplesAreDroppedAndTheWalkIsUnchanged) {
  testing::SyntheticWalkSettings ws;
  ws.segments = {{30, 0.0}, {10, 90.0}};
  const testing::SyntheticWalk walk = GenerateWalk(ws);
  const ReplayResult clean = ReplayNavigator({}, walk.accel, walk.gyro, {});
  std::vector<Vec3Sample> accel = walk.accel, gyro = walk.gyro;
  // Between two real samples, so the real streams are untouched.
  const auto corrupt = [](std::vector<Vec3Sample>& v, std::size_t i, double value) {
    v.insert(v.begin() + static_cast<std::ptrdiff_t>(i) + 1,
             {0.5 * (v[i].t_s + v[i + 1].t_s), Eigen::Vector3d(value, 0.0, 0.0)});
  };
  corrupt(accel, 500, 1e160);
  corrupt(gyro, 700, 1e160);
  corrupt(gyro, 900, -kMaxGyroRadps * 1.01);
  const ReplayResult r = ReplayNavigator({}, accel, gyro, {});
  EXPECT_EQ(r.status.dropped_samples, clean.status.dropped_samples + 3);
  ASSERT_EQ(r.trajectory.size(), clean.trajectory.size());
  ASSERT_GE(r.status.steps, 38);
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    ASSERT_TRUE(std::isfinite(r.trajectory[k].x_m) && std::isfinite(r.trajectory[k].y_m));
    EXPECT_NEAR(r.trajectory[k].x_m, clean.trajectory[k].x_m, 1e-9);
    EXPECT_NEAR(r.trajectory[k].y_m, clean.trajectory[k].y_m, 1e-9);
  }
}

// Issue 9: a 10-year clock jump gave e = 4 793 km at exit 0. Samples and scans past the jump
// are dropped and counted as time jumps; the error stays what the walk before it gives.
TEST(Navigator, ClockJumpIsDroppedNotDeadReckonedAcross) {
  testing::SyntheticWalkSettings ws;
  ws.segments = {{30, 0.0}};
  const testing::SyntheticWalk walk = GenerateWalk(ws);
  const double t_end = walk.accel.back().t_s;
  WifiScan before{t_end, {{"aa:bb:cc:00:00:01", "x", -60.0, 2437.0, 0.0}}};
  const ReplayResult clean = ReplayNavigator({}, walk.accel, walk.gyro, {}, {before});
  std::vector<Vec3Sample> accel = walk.accel;
  const double jump_s = 10.0 * 365.25 * 86400.0;
  for (int k = 1; k <= 50; ++k) {
    accel.push_back({t_end + jump_s + 0.02 * k, walk.accel.back().value});
  }
  WifiScan after = before;
  after.t_s = t_end + jump_s + 0.5;
  const ReplayResult r = ReplayNavigator({}, accel, walk.gyro, {}, {before, after});
  EXPECT_EQ(r.status.time_jumps, 51);  // 50 samples and the scan
  ASSERT_EQ(r.measurements.size(), 1u);
  EXPECT_DOUBLE_EQ(r.measurements[0].e_m, clean.measurements[0].e_m);
  EXPECT_LT(r.measurements[0].e_m, 10.0);
  EXPECT_EQ(r.status.steps, clean.status.steps);
}

TEST(StartPose, FromFirstTwoTruthPoints) {
  const StartPose p =
      StartPoseFromTruth({{0, 1, 1, 0, false}, {1, 1, 1, 0, false}, {2, 0, 2, 0, false}});
  ASSERT_TRUE(p.usable);
  EXPECT_NEAR(p.heading_rad, DegToRad(45.0), 1e-12);  // north-west: counter-clockwise 45°
  EXPECT_FALSE(StartPoseFromTruth({{0, 1, 1, 0, false}}).usable);
}

}  // namespace
}  // namespace apmap::nav
