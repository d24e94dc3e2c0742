// The "mall map" of the positioning benchmarks (position_benchmark.cc, particle_filter_
// benchmark.cc): a synthetic 200 × 100 m floor with 600 physical APs at random positions, each
// with 3 BSSIDs (the MS ILC walks' map has 1 821 BSSIDs), C ~ N(−40, 4²) dBm (−4 dB per further
// radio), n ~ U(2, 3.5), r95 ~ U(2, 8) m; scans hear every BSSID above −90 dBm with 6 dB
// shadowing and 1 dB quantisation (the real scans list up to 500 BSSIDs). Seeded.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <random>
#include <vector>

#include "apmap/position/ap_map.h"
#include "apmap/position/scan_locator.h"

namespace apmap::bench {

inline std::vector<position::MapAp> MallAps() {
  std::mt19937 rng(600);
  std::uniform_real_distribution<double> ux(0.0, 200.0), uy(0.0, 100.0), un(2.0, 3.5), ur(2.0, 8.0);
  std::normal_distribution<double> power(-40.0, 4.0);
  std::vector<position::MapAp> aps;
  for (int site = 0; site < 600; ++site) {
    const double x = ux(rng), y = uy(rng), c = power(rng), n = un(rng), r95 = ur(rng);
    for (int radio = 0; radio < 3; ++radio) {
      position::MapAp a;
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

// A scan at (x, y) at time t_s.
inline position::Scan MallScanAt(const std::vector<position::MapAp>& aps, double x, double y,
                                 double t_s, std::mt19937& rng) {
  std::normal_distribution<double> shadow(0.0, 6.0);
  position::Scan scan;
  scan.t_s = t_s;
  for (const position::MapAp& a : aps) {
    const double d = std::sqrt((x - a.x_m) * (x - a.x_m) + (y - a.y_m) * (y - a.y_m) + 1.0);
    const double rssi = std::round(a.c_dbm - 10.0 * a.n * std::log10(d) + shadow(rng));
    if (rssi >= -90.0) scan.observations.push_back({a.bssid, "", rssi, 2437.0, 0.0});
  }
  return scan;
}

// count scans at uniformly random places of the floor, t_s = 0, 1, ...
inline std::vector<position::Scan> MallScans(const std::vector<position::MapAp>& aps, int count) {
  std::mt19937 rng(64);
  std::uniform_real_distribution<double> ux(0.0, 200.0), uy(0.0, 100.0);
  std::vector<position::Scan> scans;
  for (int k = 0; k < count; ++k) {
    const double x = ux(rng), y = uy(rng);
    scans.push_back(MallScanAt(aps, x, y, k, rng));
  }
  return scans;
}

}  // namespace apmap::bench
