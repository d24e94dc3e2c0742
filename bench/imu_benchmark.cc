// Allan deviation, plain-text parsing and IMU simulation throughput (docs/performance.md,
// "## IMU characterisation"). Issue 3 target: overlapping ADEV, octave τ, 10⁷ samples ≤ 0.1 s
// on one core (allantools/NumPy: 1.9 s on this machine).
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <string>
#include <vector>

#include "apmap/formats/imu/imu_text.h"
#include "apmap/imu/allan.h"
#include "apmap/imu/imu_simulator.h"
#include "apmap/imu/random.h"

namespace {

std::vector<double> WhiteNoise(std::size_t n) {
  apmap::imu::Random rng(12345);
  std::vector<double> y(n);
  for (double& v : y) v = 0.01 * rng.Gaussian();
  return y;
}

void RunStatistic(benchmark::State& state, apmap::imu::AllanStatistic statistic) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::vector<double> y = WhiteNoise(n);
  apmap::imu::AllanOptions options;
  options.statistic = statistic;
  const auto ms = apmap::imu::AveragingFactors(apmap::imu::TauSpacing::kOctave, statistic,
                                               static_cast<std::int64_t>(n));
  for (auto _ : state) {
    auto curve = apmap::imu::ComputeDeviationOfRate(y, 0.005, ms, options);
    benchmark::DoNotOptimize(curve.points.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.counters["taus"] = static_cast<double>(ms.size());
}

void BM_OadevOctave(benchmark::State& state) {
  RunStatistic(state, apmap::imu::AllanStatistic::kOadev);
}
void BM_AdevOctave(benchmark::State& state) {
  RunStatistic(state, apmap::imu::AllanStatistic::kAdev);
}
void BM_MdevOctave(benchmark::State& state) {
  RunStatistic(state, apmap::imu::AllanStatistic::kMdev);
}
void BM_OhdevOctave(benchmark::State& state) {
  RunStatistic(state, apmap::imu::AllanStatistic::kOhdev);
}
// 10⁷ samples; 9 451 383 is the thesis' 12 h gyroscope log (§3.2.3).
BENCHMARK(BM_OadevOctave)->Arg(10'000'000)->Arg(9'451'383)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AdevOctave)->Arg(10'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MdevOctave)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OhdevOctave)->Arg(10'000'000)->Unit(benchmark::kMillisecond);

// The sums alone: OADEV octave on precomputed phase (no 80 MB allocation per call).
void BM_OadevOctaveOnPhase(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::vector<double> phase = apmap::imu::PhaseFromRate(WhiteNoise(n), 0.005);
  const auto ms = apmap::imu::AveragingFactors(apmap::imu::TauSpacing::kOctave,
                                               apmap::imu::AllanStatistic::kOadev,
                                               static_cast<std::int64_t>(n));
  for (auto _ : state) {
    auto curve = apmap::imu::ComputeDeviation(phase, 0.005, ms, apmap::imu::AllanOptions{});
    benchmark::DoNotOptimize(curve.points.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}
BENCHMARK(BM_OadevOctaveOnPhase)->Arg(10'000'000)->Unit(benchmark::kMillisecond);

void BM_PhaseFromRate(benchmark::State& state) {
  const std::vector<double> y = WhiteNoise(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    auto phase = apmap::imu::PhaseFromRate(y, 0.005);
    benchmark::DoNotOptimize(phase.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_PhaseFromRate)->Arg(10'000'000)->Unit(benchmark::kMillisecond);

void BM_ParseRateText(benchmark::State& state) {
  const std::vector<double> y = WhiteNoise(static_cast<std::size_t>(state.range(0)));
  std::string text;
  for (double v : y) text += fmt::format("{:.9e}\n", v);
  for (auto _ : state) {
    auto values = apmap::formats::ParseRateText(text, "bench");
    benchmark::DoNotOptimize(values.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_ParseRateText)->Arg(1'000'000)->Unit(benchmark::kMillisecond);

void BM_SensorErrorGenerator(benchmark::State& state) {
  apmap::imu::SensorErrors errors;
  for (auto& a : errors.axis) {
    a.white_sigma = 0.003;
    a.bias_step_sigma = 1e-6;
    a.scale = 1.01;
  }
  apmap::imu::SensorErrorGenerator gen(errors, 1);
  const Eigen::Vector3d truth(0.0, 0.0, 9.80665);
  for (auto _ : state) {
    benchmark::DoNotOptimize(gen.Apply(truth));
  }
  state.SetItemsProcessed(state.iterations());  // 3-axis samples
}
BENCHMARK(BM_SensorErrorGenerator);

}  // namespace
BENCHMARK_MAIN();
