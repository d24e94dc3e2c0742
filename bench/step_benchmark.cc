// Throughput of the step-detection pipeline (docs/performance.md, "## Step detection"):
// accelerometer samples per second through StepDetector::Update, and its parts.
// Input: a synthetic 100 Hz walk (gravity + 1.8 steps/s vertical oscillation + noise, event
// times jittered ±3 ms), generated once; the detector sees it as a stream.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "apmap/core/butterworth.h"
#include "apmap/core/resampler.h"
#include "apmap/core/units.h"
#include "apmap/nav/step_detector.h"

namespace {

struct Sample {
  double t_s;
  Eigen::Vector3d accel_mps2;
};

const std::vector<Sample>& Walk() {
  static const std::vector<Sample> walk = [] {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> jitter(-0.003, 0.003);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<Sample> out;
    const int n = 1 << 18;  // 262144 samples, 43.7 min at 100 Hz
    out.reserve(n);
    for (int i = 0; i < n; ++i) {
      const double t = i * 0.01 + jitter(rng);
      const double vertical = 2.0 * std::sin(2.0 * apmap::kPi * 1.8 * t);
      out.push_back({t, Eigen::Vector3d(noise(rng), apmap::kStandardGravity + vertical + noise(rng),
                                        noise(rng))});
    }
    return out;
  }();
  return walk;
}

void RunDetector(benchmark::State& state, const apmap::nav::StepDetectorSettings& settings) {
  const std::vector<Sample>& walk = Walk();
  apmap::nav::StepDetector detector(settings);
  std::int64_t steps = 0;
  for (auto _ : state) {
    detector.Reset();
    for (const Sample& s : walk) steps += detector.Update(s.t_s, s.accel_mps2);
    benchmark::DoNotOptimize(steps);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(walk.size()));
  state.counters["steps_per_pass"] =
      static_cast<double>(steps) / static_cast<double>(state.iterations());
}

void BM_StepDetectorDefaults(benchmark::State& state) {
  RunDetector(state, apmap::nav::StepDetectorSettings{});
}
BENCHMARK(BM_StepDetectorDefaults)->Unit(benchmark::kMillisecond);

void BM_StepDetectorThesis(benchmark::State& state) {
  RunDetector(state, apmap::nav::StepDetectorSettings::Thesis());
}
BENCHMARK(BM_StepDetectorThesis)->Unit(benchmark::kMillisecond);

void BM_ResamplerMagnitude(benchmark::State& state) {
  const std::vector<Sample>& walk = Walk();
  apmap::UniformResampler resampler;
  double sum = 0.0;
  for (auto _ : state) {
    resampler.Reset();
    for (const Sample& s : walk) {
      const int n = resampler.Push(s.t_s, s.accel_mps2.norm());
      for (int k = 0; k < n; ++k) sum += resampler.Output(k).value;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(walk.size()));
}
BENCHMARK(BM_ResamplerMagnitude)->Unit(benchmark::kMillisecond);

void BM_ButterworthOrder(benchmark::State& state) {
  apmap::ButterworthSettings settings;
  settings.order = static_cast<int>(state.range(0));
  apmap::ButterworthLowPass filter(settings);
  const std::vector<Sample>& walk = Walk();
  double sum = 0.0;
  for (auto _ : state) {
    for (const Sample& s : walk) sum += filter.Update(s.accel_mps2.y());
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(walk.size()));
}
BENCHMARK(BM_ButterworthOrder)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
