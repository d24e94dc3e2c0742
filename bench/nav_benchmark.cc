// Streaming navigation pipeline throughput: StepDetector + orientation tracking + dead
// reckoning (Navigator), fed a synthetic 100 Hz walk (accelerometer + gyroscope sample
// pairs). Reported as items/s = accelerometer + gyroscope samples per second on one core.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "apmap/core/samples.h"
#include "apmap/core/units.h"
#include "apmap/nav/navigator.h"
#include "apmap/nav/orientation_tracker.h"

namespace {

struct Samples {
  std::vector<apmap::Vec3Sample> accel;
  std::vector<apmap::Vec3Sample> gyro;
};

// 60 s of walking at 100 Hz with a turn every 10 s, phone tilted in the hand.
const Samples& Walk() {
  static const Samples samples = [] {
    Samples s;
    const Eigen::Quaterniond tilt(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitX()));
    for (int i = 0; i < 6000; ++i) {
      const double t = 0.01 * i;
      const double bounce = 2.5 * std::sin(2.0 * apmap::kPi * t / 0.55);
      const double yaw_rate = std::fmod(t, 10.0) < 2.0 ? 0.785 : 0.0;
      s.accel.push_back({t, tilt.conjugate() * Eigen::Vector3d(0.1, 0.2, 9.81 + bounce)});
      s.gyro.push_back({t, tilt.conjugate() * Eigen::Vector3d(0.01, -0.02, yaw_rate)});
    }
    return s;
  }();
  return samples;
}

template <typename Settings>
void RunNavigator(benchmark::State& state, const Settings& settings) {
  const Samples& s = Walk();
  for (auto _ : state) {
    apmap::nav::Navigator nav(settings);
    for (std::size_t i = 0; i < s.accel.size(); ++i) {
      nav.PushGyroscope(s.gyro[i].t_s, s.gyro[i].value);
      benchmark::DoNotOptimize(nav.PushAccelerometer(s.accel[i].t_s, s.accel[i].value));
    }
    benchmark::DoNotOptimize(nav.position_m());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(2 * s.accel.size()));
}

void BM_NavigatorDefaults(benchmark::State& state) {
  RunNavigator(state, apmap::nav::NavigatorSettings{});
}
BENCHMARK(BM_NavigatorDefaults)->Unit(benchmark::kMillisecond);

void BM_NavigatorThesis(benchmark::State& state) {
  RunNavigator(state, apmap::nav::NavigatorSettings::Thesis());
}
BENCHMARK(BM_NavigatorThesis)->Unit(benchmark::kMillisecond);

// Orientation tracking alone (gyroscope + accelerometer for tilt correction).
void BM_OrientationTracker(benchmark::State& state) {
  const Samples& s = Walk();
  for (auto _ : state) {
    apmap::nav::OrientationTracker tracker;
    for (std::size_t i = 0; i < s.accel.size(); ++i) {
      tracker.UpdateGyroscope(s.gyro[i].t_s, s.gyro[i].value);
      tracker.UpdateAccelerometer(s.accel[i].t_s, s.accel[i].value);
    }
    benchmark::DoNotOptimize(tracker.heading_rad());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(2 * s.accel.size()));
}
BENCHMARK(BM_OrientationTracker)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
