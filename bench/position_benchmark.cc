// Speed of the single-scan fix (position::LocateScan, issue 10: "microseconds to a few ms per
// scan"). "mall map": a synthetic 200 × 100 m floor with 600 physical APs at random positions,
// each with 3 BSSIDs (the MS ILC walks' map has 1 821 BSSIDs), C ~ N(−40, 4²) dBm,
// n ~ U(2, 3.5), r95 ~ U(2, 8) m; 64 scans at random places hearing every BSSID above −90 dBm
// (6 dB shadowing, 1 dB quantisation). One LocateScan per iteration, cycling through the scans;
// with and without negative information. Results: docs/performance.md.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "apmap/position/scan_locator.h"

namespace {

using apmap::position::ApMap;
using apmap::position::MapAp;
using apmap::position::Scan;

struct Scene {
  std::vector<MapAp> aps;
  std::vector<Scan> scans;
};

Scene Mall() {
  std::mt19937 rng(600);
  std::uniform_real_distribution<double> ux(0.0, 200.0), uy(0.0, 100.0), un(2.0, 3.5), ur(2.0, 8.0);
  std::normal_distribution<double> power(-40.0, 4.0), shadow(0.0, 6.0);
  Scene s;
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
      s.aps.push_back(a);
    }
  }
  for (int k = 0; k < 64; ++k) {
    const double x = ux(rng), y = uy(rng);
    Scan scan;
    scan.t_s = k;
    for (const MapAp& a : s.aps) {
      const double d = std::sqrt((x - a.x_m) * (x - a.x_m) + (y - a.y_m) * (y - a.y_m) + 1.0);
      const double rssi = std::round(a.c_dbm - 10.0 * a.n * std::log10(d) + shadow(rng));
      if (rssi >= -90.0) scan.observations.push_back({a.bssid, "", rssi, 2437.0, 0.0});
    }
    s.scans.push_back(std::move(scan));
  }
  return s;
}

void BM_LocateScanMall(benchmark::State& state) {
  const Scene scene = Mall();
  const ApMap map(scene.aps);
  apmap::position::ScanSettings settings;
  settings.negative_information = state.range(0) != 0;
  std::size_t k = 0, heard = 0, fixes = 0;
  for (auto _ : state) {
    const Scan& scan = scene.scans[k++ % scene.scans.size()];
    const apmap::position::Fix fix = apmap::position::LocateScan(map, scan, settings);
    benchmark::DoNotOptimize(fix.x_m);
    heard += scan.observations.size();
    ++fixes;
  }
  state.counters["bssids_heard"] = static_cast<double>(heard) / static_cast<double>(fixes);
}

}  // namespace

BENCHMARK(BM_LocateScanMall)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
