// Dead reckoning matched to a floor plan (fusion/floor_plan_matching.h): the synthetic L-shaped
// walk of fused_navigator_test.cc inside an L-shaped corridor, the navigator started 14° off;
// dead reckoning leaves the corridor, the matched path stays in it.
#include "apmap/fusion/floor_plan_matching.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "apmap/nav/replay.h"
#include "synthetic_walk.h"

namespace apmap::fusion {
namespace {

// 40 steps of 0.8 m north from (60, 20), a left turn, 30 steps west: a corridor 4 m wide
// around that path, closed at both ends.
std::vector<position::WallSegment> LCorridor() {
  return {{58.0, 18.0, 62.0, 18.0}, {62.0, 18.0, 62.0, 54.0}, {62.0, 54.0, 30.0, 54.0},
          {30.0, 54.0, 30.0, 50.0}, {30.0, 50.0, 58.0, 50.0}, {58.0, 50.0, 58.0, 18.0}};
}

TEST(MatchToFloorPlan, KeepsADriftingWalkInsideItsCorridor) {
  nav::testing::SyntheticWalkSettings w;
  w.start_m = {60.0, 20.0};
  w.segments = {{40, M_PI / 2}, {30, 0.0}};
  w.still_s = 2.0;
  w.gyro_noise_radps = 0.002;
  w.accel_noise_mps2 = 0.05;
  const nav::testing::SyntheticWalk walk = nav::testing::GenerateWalk(w);
  nav::NavigatorSettings nav;
  nav.tracker.step_length.constant_m = 0.8;
  const FusionStart start{60.0, 20.0, 0.25, 0};  // 14° off the true heading
  const position::WallMap walls(LCorridor());
  position::ParticleFilterSettings settings;
  settings.particles = 1000;
  nav.tracker.start_position_m = {60.0, 20.0};
  nav.tracker.start_heading_rad = 0.25;
  nav::ReplayResult dead = nav::ReplayNavigator(nav, walk.accel, walk.gyro, {});
  ASSERT_GE(dead.steps.size(), 65u);
  const auto matched =
      MatchToFloorPlan(dead.steps, dead.trajectory.front().t_s, walls, start, settings);
  // The replay's steps through the filter are the walk through the fusion with no AP.
  const nav::RecordedStreams streams{walk.accel, walk.gyro, {}, {}, {}};
  const position::ApMap no_aps({});
  const auto fused = FuseRecordedWalk(streams, no_aps, &walls, start, nav, settings);
  ASSERT_EQ(matched.size(), dead.steps.size() + 1);
  ASSERT_EQ(fused.size(), matched.size());
  for (std::size_t i = 0; i < matched.size(); ++i) {
    EXPECT_EQ(matched[i].t_s, fused[i].t_s) << i;
    EXPECT_EQ(matched[i].x_m, fused[i].x_m) << i;
    EXPECT_EQ(matched[i].y_m, fused[i].y_m) << i;
    EXPECT_EQ(matched[i].r95_m, fused[i].r95_m) << i;
  }
  const Eigen::Vector2d pdr_end = dead.steps.back().position_m;
  std::vector<Measurement> none;
  MoveToTrajectory(matched, dead.steps, none);
  const Eigen::Vector2d matched_end = dead.steps.back().position_m;
  const double pdr_m = (pdr_end - walk.end_m).norm(), matched_m = (matched_end - walk.end_m).norm();
  std::printf("end: dead reckoning %.2f m off, matched to the walls %.2f m\n", pdr_m, matched_m);
  EXPECT_GT(pdr_m, 8.0);
  EXPECT_LT(matched_m, 3.0);
  for (const nav::TrajectoryPoint& p : dead.steps) {  // inside the corridor, ± the filter's r95
    const bool north_leg = p.position_m.x() > 57.0 && p.position_m.x() < 63.0;
    const bool west_leg = p.position_m.y() > 49.0 && p.position_m.y() < 55.0;
    EXPECT_TRUE(north_leg || west_leg) << p.position_m.transpose();
  }
}

TEST(MoveToTrajectory, InterpolatesInTimeAndTakesEFromTheRadius) {
  const std::vector<position::FusedPoint> trajectory = {{0.0, 0.0, 0.0, 0, false, 2.0},
                                                        {10.0, 10.0, 0.0, 0, false, 4.0}};
  std::vector<nav::TrajectoryPoint> steps(1);
  steps[0].t_s = 5.0;
  std::vector<Measurement> rows(2);
  rows[0].t_s = -1.0;  // before the trajectory: its first point
  rows[1].t_s = 20.0;  // after it: the last
  MoveToTrajectory(trajectory, steps, rows);
  EXPECT_DOUBLE_EQ(steps[0].position_m.x(), 5.0);
  EXPECT_DOUBLE_EQ(steps[0].position_m.y(), 0.0);
  EXPECT_NEAR(steps[0].error_m, 3.0 * 1.25 / 2.4477468306808161, 1e-12);
  EXPECT_DOUBLE_EQ(rows[0].x_m, 0.0);
  EXPECT_DOUBLE_EQ(rows[1].x_m, 10.0);
  EXPECT_NEAR(rows[1].e_m, 4.0 * 1.25 / 2.4477468306808161, 1e-12);
  std::vector<nav::TrajectoryPoint> unchanged(1);
  unchanged[0].position_m = {7.0, 8.0};
  MoveToTrajectory({}, unchanged, rows);
  EXPECT_DOUBLE_EQ(unchanged[0].position_m.x(), 7.0);
}

}  // namespace
}  // namespace apmap::fusion
