#include "apmap/nav/trajectory_evaluation.h"

#include <gtest/gtest.h>

#include <random>

namespace apmap::nav {
namespace {

TEST(EvaluateTrack, InterpolatesAndSummarises) {
  // Trajectory moves east 1 m/s; truth is the same shifted 3 m north: constant error 3 m.
  std::vector<TimedPosition> traj{{0, 0, 0}, {10, 10, 0}};
  std::vector<TimedPosition> truth{{0, 0, 3}, {2.5, 2.5, 3}, {5, 5, 3}, {10, 10, 3}};
  const TrackEvaluation ev = EvaluateTrack(traj, truth);
  ASSERT_TRUE(ev.usable);
  ASSERT_EQ(ev.errors.size(), 4u);
  EXPECT_NEAR(ev.errors[1].estimate_m.x(), 2.5, 1e-12);
  EXPECT_NEAR(ev.mean_m, 3.0, 1e-12);
  EXPECT_NEAR(ev.median_m, 3.0, 1e-12);
  EXPECT_NEAR(ev.ate_m, 3.0, 1e-12);
  EXPECT_NEAR(ev.errors[2].distance_from_start_m, 5.0, 1e-12);
  // A constant offset has no relative error; walk shorter than 60 s → one window.
  EXPECT_NEAR(ev.rte_m, 0.0, 1e-12);
  EXPECT_EQ(ev.rte_windows, 1);
}

TEST(EvaluateTrack, AteIsRmsAndRteSeesScaleError) {
  // Estimate 10 % too long along x over 200 s at 1 m/s; truth every 10 s.
  std::vector<TimedPosition> traj, truth;
  for (int i = 0; i <= 20; ++i) {
    const double t = 10.0 * i;
    traj.push_back({t, 1.1 * t, 0});
    truth.push_back({t, t, 0});
  }
  const TrackEvaluation ev = EvaluateTrack(traj, truth, {60.0});
  // errors 0.1 t: mean 10, rms sqrt(mean(t²))·0.1.
  double ms = 0;
  for (int i = 0; i <= 20; ++i) ms += 100.0 * i * i * 0.01;
  EXPECT_NEAR(ev.ate_m, std::sqrt(ms / 21.0), 1e-9);
  EXPECT_NEAR(ev.max_m, 20.0, 1e-9);
  EXPECT_NEAR(ev.rte_m, 6.0, 1e-9);  // every 60 s window: 6 m too long
  EXPECT_EQ(ev.rte_windows, 15);     // windows start at t = 0 … 140
}

TEST(EvaluateTrack, EmptyIsUnusable) {
  EXPECT_FALSE(EvaluateTrack({}, {{0, 0, 0}}).usable);
  EXPECT_FALSE(EvaluateTrack({{0, 0, 0}}, {}).usable);
}

TEST(FitErrorModel, RecoversPlaneFromNoisySamples) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> t(0, 200), d(0, 40);
  std::normal_distribution<double> noise(0, 0.2);
  std::vector<PositionErrorSample> samples;
  for (int i = 0; i < 500; ++i) {
    PositionErrorSample s;
    s.t_since_start_s = t(rng);
    s.distance_from_start_m = d(rng);
    s.error_m =
        -0.2398 + 0.0152 * s.t_since_start_s + 0.1081 * s.distance_from_start_m + noise(rng);
    samples.push_back(s);
  }
  const ErrorModelFit fit = FitErrorModel(samples);
  ASSERT_TRUE(fit.summary.usable);
  EXPECT_NEAR(fit.model.c_m, -0.2398, 0.06);
  EXPECT_NEAR(fit.model.k1_mps, 0.0152, 0.0005);
  EXPECT_NEAR(fit.model.k2, 0.1081, 0.003);
  EXPECT_NEAR(fit.summary.residual_std, 0.2, 0.03);
  EXPECT_FALSE(FitErrorModel({}).summary.usable);
}

}  // namespace
}  // namespace apmap::nav
