// PDR + WiFi fusion over sensor streams (fusion/): a synthetic walk (nav/testing's analytic
// walker → accelerometer and gyroscope at 100 Hz) with the navigator started 0.25 rad (14°) off,
// scans drawn from the log-distance model at the true position (seeded shadowing) from a grid
// of APs; the fused track must stay near the truth where dead reckoning drifts away, the replay
// of a recorded walk must be the same as streaming it sample by sample, and without a map the
// navigator alone runs.
#include "apmap/fusion/fused_navigator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "apmap/fusion/recorded_walk_fusion.h"
#include "apmap/nav/replay.h"
#include "position/scene.h"
#include "synthetic_walk.h"

namespace apmap::fusion {
namespace {

using position::testing::GridAps;
using position::testing::MapOf;
using position::testing::Simulate;
using position::testing::TrueAp;

struct Scene {
  nav::testing::SyntheticWalk walk;
  std::vector<TrueAp> aps;
  std::vector<WifiScan> scans;
};

// 40 steps north, a left turn, 30 steps west, from (60, 20) in a 120 × 90 m grid of APs 15 m
// apart; a scan every 2 s at the true position (6 dB shadowing).
Scene MakeScene() {
  Scene s;
  nav::testing::SyntheticWalkSettings w;
  w.start_m = {60.0, 20.0};
  w.start_heading_rad = 0.0;
  w.segments = {{40, M_PI / 2}, {30, 0.0}};
  w.still_s = 2.0;
  w.gyro_noise_radps = 0.002;
  w.accel_noise_mps2 = 0.05;
  s.walk = nav::testing::GenerateWalk(w);
  s.aps = GridAps(8, 6, 15.0);
  std::mt19937 rng(7);
  const auto& truth = s.walk.truth;
  for (double t = 3.0; t < s.walk.duration_s; t += 2.0) {
    const auto after = std::lower_bound(truth.begin(), truth.end(), t,
                                        [](const TruthPoint& p, double ts) { return p.t_s < ts; });
    if (after == truth.begin() || after == truth.end()) continue;
    const TruthPoint& a = *(after - 1);
    const double f = (t - a.t_s) / (after->t_s - a.t_s);
    WifiScan scan = Simulate(s.aps, a.x_m + f * (after->x_m - a.x_m),
                             a.y_m + f * (after->y_m - a.y_m), 0, 6.0, rng);
    scan.t_s = t;
    s.scans.push_back(scan);
  }
  return s;
}

// The navigator with the walk's true step length (the error under test is the heading).
nav::NavigatorSettings OffStart() {
  nav::NavigatorSettings n;
  n.tracker.step_length.constant_m = 0.8;
  return n;
}

double TruthErrorAtEnd(double x_m, double y_m, const Scene& s) {
  return std::hypot(x_m - s.walk.end_m.x(), y_m - s.walk.end_m.y());
}

TEST(FuseRecordedWalk, StaysOnTheWalkWhereDeadReckoningDrifts) {
  const Scene s = MakeScene();
  const position::ApMap map(MapOf(s.aps, 2.0, false));
  const nav::RecordedStreams streams{s.walk.accel, s.walk.gyro, {}, {}, s.scans};
  const FusionStart start{60.0, 20.0, 0.25, 0};  // 14° off the true start heading
  position::ParticleFilterSettings settings;
  settings.particles = 1000;
  const auto fused = FuseRecordedWalk(streams, map, nullptr, start, OffStart(), settings);

  nav::NavigatorSettings pdr = OffStart();
  pdr.tracker.start_position_m = {60.0, 20.0};
  pdr.tracker.start_heading_rad = 0.25;
  const nav::ReplayResult dead = nav::ReplayNavigator(pdr, s.walk.accel, s.walk.gyro, {});
  ASSERT_GE(dead.steps.size(), 65u);
  const auto& end = dead.steps.back().position_m;
  const double pdr_error_m = TruthErrorAtEnd(end.x(), end.y(), s);
  ASSERT_FALSE(fused.empty());
  const double fused_error_m = TruthErrorAtEnd(fused.back().x_m, fused.back().y_m, s);
  // The end is 40 m from the start, so 14° off puts dead reckoning 2 · 40 · sin 7° ≈ 9.8 m
  // away; 30 scans of 6 dB shadowing from APs 15 m apart pull the track back.
  EXPECT_GT(pdr_error_m, 8.0);
  EXPECT_LT(fused_error_m, 3.0);
  std::printf("dead reckoning %.2f m, fused %.2f m at the end\n", pdr_error_m, fused_error_m);
  // One point at the start, one per step and one per scan used.
  EXPECT_EQ(fused.size(), 1 + dead.steps.size() + s.scans.size());
  EXPECT_EQ(fused.front().t_s, s.walk.accel.front().t_s);
}

TEST(FusedNavigator, StreamingIsTheReplayBitForBit) {
  const Scene s = MakeScene();
  const position::ApMap map(MapOf(s.aps, 2.0, false));
  position::ParticleFilterSettings settings;
  settings.particles = 1000;
  const auto replayed = FuseRecordedWalk({s.walk.accel, s.walk.gyro, {}, {}, s.scans}, map, nullptr,
                                         std::nullopt, OffStart(), settings);

  FusedNavigator phone(OffStart());
  phone.StartFusion(map, settings, nullptr, false);
  std::vector<position::FilterEstimate> out;
  int steps = 0, scans = 0;
  phone.SetStepCallback([&](const nav::TrajectoryPoint&) { ++steps; });
  phone.SetFusedCallback([&](const position::FilterEstimate& e, FusedEvent event) {
    out.push_back(e);
    scans += event == FusedEvent::kScan ? 1 : 0;
  });
  // The phone's order: the samples of each 10 ms, gyroscope first; a scan when it completes.
  std::size_t k = 0;
  for (std::size_t i = 0; i < s.walk.accel.size(); ++i) {
    while (k < s.scans.size() && s.scans[k].t_s < s.walk.accel[i].t_s) {
      phone.PushWifiScan(s.scans[k++], nullptr);
    }
    phone.PushGyroscope(s.walk.gyro[i].t_s, s.walk.gyro[i].value);
    phone.PushAccelerometer(s.walk.accel[i].t_s, s.walk.accel[i].value);
  }
  ASSERT_EQ(out.size(), replayed.size());
  for (std::size_t j = 0; j < out.size(); ++j) {
    EXPECT_EQ(out[j].x_m, replayed[j].x_m) << j;
    EXPECT_EQ(out[j].y_m, replayed[j].y_m) << j;
    EXPECT_EQ(out[j].r95_m, replayed[j].r95_m) << j;
  }
  EXPECT_EQ(steps, phone.navigator().step_count());
  EXPECT_EQ(static_cast<std::size_t>(scans), s.scans.size());  // unknown start: all used
  // The unknown start converges too.
  const double unknown_error_m = TruthErrorAtEnd(out.back().x_m, out.back().y_m, s);
  std::printf("unknown start: %.2f m at the end\n", unknown_error_m);
  EXPECT_LT(unknown_error_m, 4.0);
}

TEST(FusedNavigator, WithoutAMapTheNavigatorRunsAlone) {
  const Scene s = MakeScene();
  FusedNavigator phone(OffStart());
  int fused = 0;
  phone.SetFusedCallback([&](const position::FilterEstimate&, FusedEvent) { ++fused; });
  std::vector<Measurement> measurements;
  for (std::size_t i = 0; i < s.walk.accel.size(); ++i) {
    phone.PushGyroscope(s.walk.gyro[i].t_s, s.walk.gyro[i].value);
    phone.PushAccelerometer(s.walk.accel[i].t_s, s.walk.accel[i].value);
  }
  phone.PushWifiScan(s.scans.back(), &measurements);
  EXPECT_EQ(phone.filter(), nullptr);
  EXPECT_EQ(fused, 0);
  EXPECT_EQ(measurements.size(), s.scans.back().observations.size());
  EXPECT_GE(phone.navigator().step_count(), 65);

  const position::ApMap map(MapOf(s.aps, 2.0, false));
  position::ParticleFilterSettings bad;
  bad.particles = 0;
  EXPECT_THROW(phone.StartFusion(map, bad, nullptr, true), std::invalid_argument);
  EXPECT_EQ(phone.filter(), nullptr);
  phone.StartFusion(map, {}, nullptr, true);
  ASSERT_NE(phone.filter(), nullptr);
  EXPECT_TRUE(phone.filter()->estimate().initialised);  // known start: at the navigator
  EXPECT_NEAR(phone.filter()->estimate().x_m, phone.navigator().position_m().x(), 1.0);
  phone.StopFusion();
  EXPECT_EQ(phone.filter(), nullptr);
}

}  // namespace
}  // namespace apmap::fusion
