// Speed of the default `joint` method on what real WiFi walks look like: many small APs.
// "mall": a synthetic 200 × 100 m floor, 1 000 APs at random positions, each heard at 8–60
// random places within 35 m (RSSI from C ~ N(−40, 4²) dBm, n ~ U(2, 3.5), 4 dB shadowing,
// 1 dB quantisation, nothing below −90 dBm), every 4th AP a dual-band twin (next MAC, 5 GHz,
// 8 dB weaker). The whole LocateAccessPoints job with the defaults (site prior: two passes;
// merging; uncertainty terms), 1 and 2 threads, wall time. Results: docs/performance.md.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "apmap/core/units.h"
#include "apmap/locate/ap_locator.h"
#include "apmap/radio/path_loss.h"

namespace {

using apmap::Measurement;

std::vector<Measurement> Mall() {
  std::mt19937 rng(1000);
  std::uniform_real_distribution<double> ux(0.0, 200.0), uy(0.0, 100.0), unit(0.0, 1.0),
      un(2.0, 3.5);
  std::uniform_int_distribution<int> count(8, 60);
  std::normal_distribution<double> shadow(0.0, 4.0), power(-40.0, 4.0);
  std::vector<Measurement> out;
  for (int ap = 0; ap < 1000; ++ap) {
    const double ax = ux(rng), ay = uy(rng);
    const apmap::radio::PathLossModel model{power(rng), un(rng)};
    const bool twin = ap % 4 == 0;
    const int heard = count(rng);
    for (int k = 0; k < heard; ++k) {
      const double r = 35.0 * std::sqrt(unit(rng)), phi = 2.0 * apmap::kPi * unit(rng);
      Measurement m;
      m.t_s = k;
      m.x_m = ax + r * std::cos(phi);
      m.y_m = ay + r * std::sin(phi);
      const double rssi = std::round(model.RssiAtDistance(std::sqrt(r * r + 1.0)) + shadow(rng));
      for (int band = 0; band < (twin ? 2 : 1); ++band) {
        m.bssid = fmt::format("00:1c:{:02x}:{:02x}:00:{:02x}", ap / 256, ap % 256, 16 + band);
        m.ssid = fmt::format("shop{}", ap);
        m.freq_mhz = band == 0 ? 2437.0 : 5180.0;
        m.rssi_dbm = rssi - 8.0 * band + (band == 1 ? std::round(shadow(rng)) : 0.0);
        if (m.rssi_dbm < -90.0 || m.rssi_dbm >= 0.0) continue;
        out.push_back(m);
      }
    }
  }
  return out;
}

const std::vector<Measurement>& MallData() {
  static const std::vector<Measurement> data = Mall();
  return data;
}

void BM_JointMall(benchmark::State& state) {
  const auto& all = MallData();
  apmap::locate::LocateSettings s;
  s.threads = static_cast<int>(state.range(0));
  std::size_t aps = 0;
  for (auto _ : state) {
    const auto summary = apmap::locate::LocateAccessPoints(all, s);
    aps = summary.aps.size();
    benchmark::DoNotOptimize(summary.aps.data());
  }
  state.counters["bssids"] = static_cast<double>(aps);
  state.counters["measurements"] = static_cast<double>(all.size());
}
BENCHMARK(BM_JointMall)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
