#include "apmap/nav/navigator.h"

#include <gtest/gtest.h>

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

TEST(StartPose, FromFirstTwoTruthPoints) {
  const StartPose p =
      StartPoseFromTruth({{0, 1, 1, 0, false}, {1, 1, 1, 0, false}, {2, 0, 2, 0, false}});
  ASSERT_TRUE(p.usable);
  EXPECT_NEAR(p.heading_rad, DegToRad(45.0), 1e-12);  // north-west: counter-clockwise 45°
  EXPECT_FALSE(StartPoseFromTruth({{0, 1, 1, 0, false}}).usable);
}

}  // namespace
}  // namespace apmap::nav
