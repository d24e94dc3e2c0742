// Speed of the PDR + WiFi particle filter (position::ParticleFilter, issue 10: it must run on
// a phone, step by step). The "mall map" of position_benchmark.cc (200 × 100 m, 600 APs × 3
// BSSIDs, 6 dB shadowing): a walk of 0.7 m steps along the floor, a scan every 3 steps.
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

namespace {

using apmap::position::ApMap;
using apmap::position::MapAp;
using apmap::position::ParticleFilter;
using apmap::position::ParticleFilterSettings;
using apmap::position::Scan;
using apmap::position::WallMap;
using apmap::position::WallSegment;

std::vector<MapAp> MallAps() {
  std::mt19937 rng(600);
  std::uniform_real_distribution<double> ux(0.0, 200.0), uy(0.0, 100.0), un(2.0, 3.5), ur(2.0, 8.0);
  std::normal_distribution<double> power(-40.0, 4.0);
  std::vector<MapAp> aps;
  for (int site = 0; site < 600; ++site) {
    const double x = ux(rng), y = uy(rng), c = power(rng), n = un(rng), r95 = ur(rng);
    for (int radio = 0; radio < 3; ++radio) {
      MapAp a;
      a.bssid = fmt::format("02:00:00:{:02x}:{:02x}:{:02x}", site >> 8, site & 0xff, radio);
      a.x_m = x;
      a.y_m = y;
      a.c_dbm = c - 4.0 * radio;
      a.n = n;
      a.r95_m = r95;
      aps.push_back(a);
    }
  }
  return aps;
}

Scan ScanAt(const std::vector<MapAp>& aps, double x, double y, double t_s, std::mt19937& rng) {
  std::normal_distribution<double> shadow(0.0, 6.0);
  Scan scan;
  scan.t_s = t_s;
  for (const MapAp& a : aps) {
    const double d = std::sqrt((x - a.x_m) * (x - a.x_m) + (y - a.y_m) * (y - a.y_m) + 1.0);
    const double rssi = std::round(a.c_dbm - 10.0 * a.n * std::log10(d) + shadow(rng));
    if (rssi >= -90.0) scan.observations.push_back({a.bssid, "", rssi, 2437.0, 0.0});
  }
  return scan;
}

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
  for (int k = 0; k < 32; ++k) scans.push_back(ScanAt(aps, 100.0, 50.0, 1.0 + k, rng));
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
