// Speed of the single-scan fix (issue 10: "microseconds to a few ms per scan") on the mall map
// of mall_scene.h, 64 scans at random places, one fix per iteration cycling through them, with
// and without negative information: position::ScanLocator::Locate (one locator reused: no
// allocation per call) and the convenience position::LocateScan (a locator per call). Results:
// docs/performance.md.
#include <benchmark/benchmark.h>

#include <vector>

#include "apmap/position/scan_locator.h"
#include "mall_scene.h"

namespace {

using apmap::position::ApMap;
using apmap::position::Scan;

struct Scene {
  std::vector<apmap::position::MapAp> aps = apmap::bench::MallAps();
  ApMap map{aps};
  std::vector<Scan> scans = apmap::bench::MallScans(aps, 64);
};

const Scene& TheScene() {
  static const Scene scene;
  return scene;
}

void Count(benchmark::State& state, std::size_t heard, std::size_t fixes) {
  state.counters["bssids_heard"] = static_cast<double>(heard) / static_cast<double>(fixes);
}

void BM_ScanLocatorMall(benchmark::State& state) {
  const Scene& scene = TheScene();
  apmap::position::ScanSettings settings;
  settings.negative_information = state.range(0) != 0;
  apmap::position::ScanLocator locator(scene.map, settings);
  std::size_t k = 0, heard = 0, fixes = 0;
  for (auto _ : state) {
    const Scan& scan = scene.scans[k++ % scene.scans.size()];
    const apmap::position::Fix fix = locator.Locate(scan);
    benchmark::DoNotOptimize(fix.x_m);
    heard += scan.observations.size();
    ++fixes;
  }
  Count(state, heard, fixes);
}

void BM_LocateScanMall(benchmark::State& state) {
  const Scene& scene = TheScene();
  apmap::position::ScanSettings settings;
  settings.negative_information = state.range(0) != 0;
  std::size_t k = 0, heard = 0, fixes = 0;
  for (auto _ : state) {
    const Scan& scan = scene.scans[k++ % scene.scans.size()];
    const apmap::position::Fix fix = apmap::position::LocateScan(scene.map, scan, settings);
    benchmark::DoNotOptimize(fix.x_m);
    heard += scan.observations.size();
    ++fixes;
  }
  Count(state, heard, fixes);
}

}  // namespace

BENCHMARK(BM_ScanLocatorMall)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocateScanMall)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
