// Speed of the PDR + WiFi particle filter (position::ParticleFilter, issue 10: it must run on
// a phone, step by step). The mall map of mall_scene.h (200 × 100 m, 600 APs × 3 BSSIDs, 6 dB
// shadowing): a walk of 0.7 m steps along the floor, a scan every 3 steps.
// Predict: one step for N particles (with and without the MS ILC floor plan's kind of walls: a
// 2 m grid of 400 wall segments). Update: one scan for N particles, with and without negative
// information. Results: docs/performance.md.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "apmap/position/particle_filter.h"
#include "mall_scene.h"

namespace {

using apmap::bench::MallAps;
using apmap::bench::MallScanAt;
using apmap::position::ApMap;
using apmap::position::MapAp;
using apmap::position::ParticleFilter;
using apmap::position::ParticleFilterSettings;
using apmap::position::Scan;
using apmap::position::WallMap;
using apmap::position::WallSegment;

// Shop fronts: 20 × 20 segments of 3 m on a 10 m grid (the scale of a mall's floor plan).
std::vector<WallSegment> Walls() {
  std::vector<WallSegment> walls;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) walls.push_back({10.0 * i, 5.0 * j, 10.0 * i + 3.0, 5.0 * j});
  }
  return walls;
}

void BM_Predict(benchmark::State& state) {
  static const ApMap map(MallAps());
  static const WallMap walls(Walls());
  ParticleFilterSettings s;
  s.particles = static_cast<std::size_t>(state.range(0));
  ParticleFilter f(map, s, state.range(1) != 0 ? &walls : nullptr);
  f.StartKnown({100.0, 50.0, 0, 0.0});
  double t = 0.0;
  for (auto _ : state) {
    t += 0.6;
    f.Predict({t, 0.7, std::sin(0.1 * t)});  // weaving, so the cloud stays in the floor
    benchmark::DoNotOptimize(f.estimate().x_m);
  }
  state.SetLabel(fmt::format("{} particles{}", s.particles, state.range(1) ? ", walls" : ""));
}
BENCHMARK(BM_Predict)
    ->Args({500, 0})
    ->Args({2000, 0})
    ->Args({2000, 1})
    ->Args({10000, 0})
    ->Unit(benchmark::kMicrosecond);

void BM_Update(benchmark::State& state) {
  static const std::vector<MapAp> aps = MallAps();
  static const ApMap map(aps);
  std::mt19937 rng(3);
  std::vector<Scan> scans;
  for (int k = 0; k < 32; ++k) scans.push_back(MallScanAt(aps, 100.0, 50.0, 1.0 + k, rng));
  ParticleFilterSettings s;
  s.particles = static_cast<std::size_t>(state.range(0));
  s.scan.negative_information = state.range(1) != 0;
  ParticleFilter f(map, s);
  f.StartKnown({100.0, 50.0, 0, 0.0});
  std::size_t k = 0;
  for (auto _ : state) {
    Scan& scan = scans[k++ % scans.size()];
    scan.t_s += 100.0;  // a new sighting each time (cached repeats would be skipped)
    benchmark::DoNotOptimize(f.Update(scan));
  }
  state.SetLabel(fmt::format("{} particles, negative information {}", s.particles,
                             state.range(1) ? "on" : "off"));
}
BENCHMARK(BM_Update)
    ->Args({500, 1})
    ->Args({2000, 0})
    ->Args({2000, 1})
    ->Args({10000, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
