// Simulator and strapdown INS known answers: thesis §4.1 worked example, §3.1.2 variance
// growth of integrated noise, README check 10 Allan variance of simulated noise, and a
// simulated log fed back through the Allan read-out.
#include <gtest/gtest.h>

#include <cmath>

#include "apmap/core/units.h"
#include "apmap/imu/allan.h"
#include "apmap/imu/drift_experiment.h"
#include "apmap/imu/imu_log_simulation.h"
#include "apmap/imu/noise_readout.h"
#include "apmap/imu/strapdown.h"

namespace apmap::imu {
namespace {

TEST(StrapdownTest, ThesisOneDegreeTiltExample) {
  // §4.1: constant 1° orientation error about y, perfect accelerometer, g = 9.81, 30 s →
  // p = (77.0436, 0, −0.6723) m.
  const double g = 9.81;
  StrapdownState initial;
  initial.q_world_body = QuaternionFromRotationVector(Vector3(0.0, DegToRad(1.0), 0.0));
  Strapdown ins(initial, g);
  for (int k = 0; k < 3000; ++k) ins.Update(Vector3::Zero(), Vector3(0.0, 0.0, g), 0.01);
  EXPECT_NEAR(ins.state().p_world.x(), 77.0436, 0.01);
  EXPECT_NEAR(ins.state().p_world.y(), 0.0, 1e-12);
  EXPECT_NEAR(ins.state().p_world.z(), -0.6723, 0.01);
  EXPECT_NEAR(ins.state().v_world.x(), 5.1362, 1e-3);
}

TEST(StrapdownTest, FollowsWalkScenarioWithPerfectSensors) {
  WalkSettings w;
  w.duration_s = 20.0;
  const auto walk = MakeWalkScenario(w);
  SamplingModel sampling;
  sampling.rate_hz = 400.0;
  const SimulatedImuLog log = SimulateImuLog(*walk, ImuErrorModel{}, sampling, 7);
  const TrajectoryState start = walk->At(0.0);
  Strapdown ins({start.q_world_body, start.v_world, start.p_world});
  for (std::size_t k = 0; k + 1 < log.gyro.size(); ++k) {
    // Midpoint truth as the held sample keeps the rectangular integration second order.
    const TrajectoryState mid = walk->At(0.5 * (log.gyro[k].t_s + log.gyro[k + 1].t_s));
    ins.Update(mid.omega_body, mid.specific_force_body, log.gyro[k + 1].t_s - log.gyro[k].t_s);
  }
  const TrajectoryState end = walk->At(log.gyro.back().t_s);
  EXPECT_LT((ins.state().p_world - end.p_world).norm(), 0.05);  // 26 m walk with one turn
  EXPECT_GT(end.p_world.norm(), 15.0);                          // 10 s east, a 90° turn, 8 s north
  EXPECT_EQ(log.step_times_s.size(), 36u);                      // 1.8 steps/s × 20 s
}

// Issue 9: `simulate imu --rotation-dps 1e308` wrote 100 NaN accelerometer rows (and inf gyro
// rows) with exit 0, rows every reader then drops. Beyond a phone's range is now refused.
TEST(SimulatorTest, RefusesSamplesNoPhoneCanMeasure) {
  SamplingModel sampling;
  sampling.rate_hz = 100.0;
  const auto fast =
      MakeConstantRotationScenario(1.0, Quaternion::Identity(), Vector3(0.0, 0.0, DegToRad(1e308)));
  EXPECT_THROW(SimulateImuLog(*fast, ImuErrorModel{}, sampling, 1), std::invalid_argument);
  // 2000 °/s (a phone gyroscope's usual full scale) is fine.
  const auto spin = MakeConstantRotationScenario(1.0, Quaternion::Identity(),
                                                 Vector3(0.0, 0.0, DegToRad(2000.0)));
  const SimulatedImuLog log = SimulateImuLog(*spin, ImuErrorModel{}, sampling, 1);
  ASSERT_FALSE(log.gyro.empty());
  EXPECT_NEAR(log.gyro.back().value.z(), DegToRad(2000.0), 1e-9);
}

// Over 1000 seeded runs, the sample variance of a Gaussian quantity has relative standard
// error √(2/999) = 4.5 %; pooling the 3 independent axes makes it 2.6 %, so the 5 %
// tolerance is ~1.9 standard errors (the seeds are fixed, so the test is deterministic).
TEST(NoiseGrowthTest, IntegratedGyroNoiseVariance) {
  const double dt = 0.01, sigma = 0.2;
  const int n = 200, runs = 1000;
  SensorErrors e;
  for (auto& a : e.axis) a.white_sigma = sigma;
  double sum2 = 0.0;
  for (int r = 0; r < runs; ++r) {
    SensorErrorGenerator gen(e, RunSeed(42, std::uint64_t(r)));
    Vector3 theta = Vector3::Zero();
    for (int k = 0; k < n; ++k) theta += dt * gen.Apply(Vector3::Zero());
    sum2 += theta.squaredNorm();
  }
  const double t = n * dt;
  EXPECT_NEAR(sum2 / (3.0 * runs), dt * t * sigma * sigma, 0.05 * dt * t * sigma * sigma);
}

TEST(NoiseGrowthTest, DoubleIntegratedAccelNoiseVariance) {
  // Through the strapdown INS with a perfect gyroscope: Var s(t) ≈ δt·t³·σ²/3 (§3.1.2); the
  // approximation's own error is 3/(2n) = 0.3 % for n = 500.
  const double dt = 0.01, sigma = 0.1, g = 9.80665;
  const int n = 500, runs = 1000;
  SensorErrors e;
  for (auto& a : e.axis) a.white_sigma = sigma;
  double sum2 = 0.0;
  for (int r = 0; r < runs; ++r) {
    SensorErrorGenerator gen(e, RunSeed(43, std::uint64_t(r)));
    Strapdown ins(StrapdownState{}, g);
    for (int k = 0; k < n; ++k) ins.Update(Vector3::Zero(), gen.Apply(Vector3(0, 0, g)), dt);
    sum2 += ins.state().p_world.squaredNorm();
  }
  const double t = n * dt;
  const double want = dt * t * t * t * sigma * sigma / 3.0;
  EXPECT_NEAR(sum2 / (3.0 * runs), want, 0.05 * want);
}

TEST(SimulatorTest, AllanVarianceOfSimulatedNoise) {
  // README check 10: averaged over 100 seeds, within 3 standard errors of theory.
  const double dt = 0.01, n_density = 1e-3, k_density = 2e-4;
  const int seeds = 100, samples = 20000;
  const std::int64_t ms[] = {10, 100, 1000};
  for (int process = 0; process < 2; ++process) {
    SensorErrors e;
    if (process == 0) e.axis[0].white_sigma = n_density / std::sqrt(dt);
    if (process == 1) e.axis[0].bias_step_sigma = k_density * std::sqrt(dt);
    std::vector<double> sum(3, 0.0), sum2(3, 0.0);
    for (int s = 0; s < seeds; ++s) {
      SensorErrorGenerator gen(e, RunSeed(99 + std::uint64_t(process), std::uint64_t(s)));
      std::vector<double> y(samples);
      for (double& v : y) v = gen.Apply(Vector3::Zero()).x();
      const AllanCurve c = ComputeDeviationOfRate(y, dt, ms, AllanOptions{});
      for (int k = 0; k < 3; ++k) {
        const double avar = c.points[std::size_t(k)].deviation * c.points[std::size_t(k)].deviation;
        sum[std::size_t(k)] += avar;
        sum2[std::size_t(k)] += avar * avar;
      }
    }
    for (std::size_t k = 0; k < 3; ++k) {
      const double tau = double(ms[k]) * dt;
      const double theory = process == 0 ? n_density * n_density / tau
                                         : k_density * k_density * tau / 3.0 +
                                               k_density * k_density * dt * dt / (6.0 * tau);
      const double mean = sum[k] / seeds;
      const double se = std::sqrt((sum2[k] / seeds - mean * mean) / (seeds - 1));
      EXPECT_NEAR(mean, theory, 3.0 * se) << "process " << process << " tau " << tau;
    }
  }
}

TEST(SimulatorTest, SimulatedLogRoundTripsThroughAllanReadout) {
  // 1 h at 100 Hz with N = 1e-3 rad/s/√Hz and K = 2e-4 rad/s²/√Hz (white and random-walk
  // lines cross at τ = 3N²/K² = 0.075 s, so a dozen octaves sit on the +½ line). Spread seen
  // over seeds 1–20: weighted-fit N within ±3.2 %, +½-line K from −32 % to +45 % (a 1 h log
  // holds few independent long averages; the 1/σ⁴-weighted K is biased low, down to −60 %),
  // and the true curve inside the 95 % EDF interval at 15–18 of the 18 octave τ. Tolerances:
  // N 5 %, K 50 %, ≥ 14 of 18 inside.
  const double dt = 0.01, n_true = 1e-3, k_true = 2e-4;
  SensorErrors e;
  e.axis[2].white_sigma = WhiteSigmaFromRandomWalk(n_true, dt);
  e.axis[2].bias_step_sigma = BiasStepSigmaFromRateRandomWalk(k_true, dt);
  const auto ms = AveragingFactors(TauSpacing::kOctave, AllanStatistic::kOadev, 360000);
  AllanOptions options;
  options.confidence = 0.95;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SensorErrorGenerator gen(e, seed);
    std::vector<double> y(360000);
    for (double& v : y) v = gen.Apply(Vector3::Zero()).z();
    const AllanCurve curve = ComputeDeviationOfRate(y, dt, ms, options);
    const NoiseReadout r = ReadNoise(curve);
    ASSERT_TRUE(r.wls_usable);
    EXPECT_NEAR(r.wls_white, n_true, 0.05 * n_true) << "seed " << seed;
    EXPECT_NEAR(r.rate_random_walk.value, k_true, 0.5 * k_true) << "seed " << seed;
    int inside = 0;
    for (const AllanPoint& p : curve.points) {
      const double theory = std::sqrt(n_true * n_true / p.tau_s + k_true * k_true * p.tau_s / 3.0 +
                                      k_true * k_true * dt * dt / (6.0 * p.tau_s));
      if (theory >= p.edf_lo && theory <= p.edf_hi) ++inside;
    }
    EXPECT_GE(inside, 14) << "seed " << seed;
  }
}

TEST(SimulatorTest, JitteredClockHasRequestedMeanRateAndJitter) {
  SamplingModel m;
  m.rate_hz = 200.0;
  m.jitter_s = 0.0005;
  SampleClock clock(m, 5);
  double prev = clock.Next(), sum = 0.0, sum2 = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double t = clock.Next();
    sum += t - prev;
    sum2 += (t - prev) * (t - prev);
    prev = t;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.005, 0.005 * 0.002);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.0005, 0.0005 * 0.03);
  m.rate_hz = -1.0;
  EXPECT_THROW(SampleClock(m, 1), std::invalid_argument);
}

TEST(DriftExperimentTest, PerfectSensorsDoNotDriftAndZuptHelps) {
  DriftExperimentSettings s;
  s.runs = 20;
  s.duration_s = 10.0;
  s.errors = ThesisTable41Errors();
  s.perfect_gyro = true;
  s.perfect_accel = true;
  EXPECT_LT(RunDriftExperiment(s).mean_drift_m.back(), 1e-9);
  s.perfect_gyro = false;
  s.perfect_accel = false;
  const DriftCurve free = RunDriftExperiment(s);
  s.zupt_period_s = 1.0;
  s.orientation_fix = true;
  const DriftCurve zupt = RunDriftExperiment(s);
  EXPECT_LT(zupt.mean_drift_m.back(), 0.1 * free.mean_drift_m.back());
  // Drift grows faster than linearly without updates.
  EXPECT_GT(free.mean_drift_m.back(), 2.5 * free.mean_drift_m[free.t_s.size() / 2 - 1]);
}

}  // namespace
}  // namespace apmap::imu
