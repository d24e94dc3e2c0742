// AHRS update cost per sample (nav/ahrs.h): one gyroscope + accelerometer + magnetometer triple
// of a synthetic 50 Hz walk per iteration (items/s = triples per second on one core), with and
// without the magnetometer, and the heading path through the orientation tracker.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "apmap/core/samples.h"
#include "apmap/core/units.h"
#include "apmap/nav/ahrs.h"
#include "apmap/nav/orientation_tracker.h"

namespace {

struct Triple {
  double t_s;
  Eigen::Vector3d gyro, accel, mag;
};

// 60 s at 50 Hz: turning 45°/s for 2 s of every 10, step bounce, a disturbance now and then.
const std::vector<Triple>& Walk() {
  static const std::vector<Triple> samples = [] {
    std::vector<Triple> s;
    double yaw = 0.0;
    for (int i = 0; i < 3000; ++i) {
      const double t = 0.02 * i;
      const double yaw_rate = std::fmod(t, 10.0) < 2.0 ? 0.785 : 0.0;
      yaw += 0.02 * yaw_rate;
      const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
      const double bounce = 2.5 * std::sin(2.0 * apmap::kPi * t / 0.55);
      const Eigen::Vector3d field(std::fmod(t, 7.0) < 1.0 ? 30.0 : 0.0, 34.0, -34.0);
      s.push_back({t, {0.001, -0.002, yaw_rate}, {0.1, 0.2, 9.81 + bounce}, q.conjugate() * field});
    }
    return s;
  }();
  return samples;
}

void AhrsUpdate(benchmark::State& state) {
  apmap::nav::AhrsSettings settings;
  settings.use_magnetometer = state.range(0) != 0;
  apmap::nav::Ahrs ahrs(settings);
  const auto& walk = Walk();
  std::size_t i = 0;
  double t_offset = 0.0;
  for (auto _ : state) {
    const Triple& s = walk[i];
    const double t = s.t_s + t_offset;
    ahrs.UpdateGyroscope(t, s.gyro);
    ahrs.UpdateAccelerometer(t, s.accel);
    ahrs.UpdateMagnetometer(t, s.mag);
    benchmark::DoNotOptimize(ahrs.q_world_body());
    if (++i == walk.size()) {  // keep time increasing
      i = 0;
      t_offset += 60.02;
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(AhrsUpdate)->Arg(1)->Arg(0)->ArgName("magnetometer");

// The same triples through OrientationTracker with kAhrs, reading the heading each time.
void OrientationTrackerAhrsHeading(benchmark::State& state) {
  apmap::nav::OrientationSettings settings;
  settings.heading_source = apmap::nav::HeadingSource::kAhrs;
  apmap::nav::OrientationTracker tracker(settings, 0.0);
  const auto& walk = Walk();
  std::size_t i = 0;
  double t_offset = 0.0;
  for (auto _ : state) {
    const Triple& s = walk[i];
    const double t = s.t_s + t_offset;
    tracker.UpdateGyroscope(t, s.gyro);
    tracker.UpdateAccelerometer(t, s.accel);
    tracker.UpdateMagnetometer(t, s.mag);
    benchmark::DoNotOptimize(tracker.heading_rad());
    if (++i == walk.size()) {
      i = 0;
      t_offset += 60.02;
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(OrientationTrackerAhrsHeading);

}  // namespace

BENCHMARK_MAIN();
