// Simulated scenes for the position tests: APs at known positions with known (C, n), a phone at
// a known position, a scan drawn from the log-distance model with Gaussian shadowing (seeded),
// readings below the detection threshold not heard.
#pragma once

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "apmap/position/ap_map.h"
#include "apmap/position/scan_locator.h"

namespace apmap::position::testing {

struct TrueAp {
  double x_m, y_m;
  int floor = 0;
  double c_dbm = -35.0, n = 3.0;
};

inline std::string Bssid(int k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "02:00:00:00:%02x:%02x", (k >> 8) & 0xff, k & 0xff);
  return buf;
}

// APs every spacing_m on a grid over [0, nx·spacing) × [0, ny·spacing), one floor.
inline std::vector<TrueAp> GridAps(int nx, int ny, double spacing_m, int floor = 0) {
  std::vector<TrueAp> out;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      out.push_back({(i + 0.5) * spacing_m, (j + 0.5) * spacing_m, floor});
    }
  }
  return out;
}

// The map of the true APs, positions as given (callers perturb them), with r95 and the fits.
inline std::vector<MapAp> MapOf(const std::vector<TrueAp>& aps, double r95_m, bool floors) {
  std::vector<MapAp> out;
  for (std::size_t k = 0; k < aps.size(); ++k) {
    MapAp a;
    a.bssid = Bssid(static_cast<int>(k));
    a.x_m = aps[k].x_m;
    a.y_m = aps[k].y_m;
    a.floor = aps[k].floor;
    a.has_floor = floors;
    a.r95_m = r95_m;
    a.c_dbm = aps[k].c_dbm;
    a.n = aps[k].n;
    out.push_back(a);
  }
  return out;
}

// A scan at (x, y) on floor: model RSSI (1 m AP height, 15 dB and 4 m per floor apart) plus
// shadowing per reading and offset_db common to every reading of the scan (the phone's
// orientation and the walker's body: scan_likelihood.h); readings below threshold_dbm are not
// heard.
inline Scan Simulate(const std::vector<TrueAp>& aps, double x_m, double y_m, int floor,
                     double shadowing_db, std::mt19937& rng, double threshold_dbm = -90.0,
                     double offset_db = 0.0) {
  std::normal_distribution<double> noise(0.0, shadowing_db);
  Scan scan;
  for (std::size_t k = 0; k < aps.size(); ++k) {
    const TrueAp& a = aps[k];
    const int apart = std::abs(a.floor - floor);
    const double dz = 4.0 * apart;
    const double d =
        std::sqrt((x_m - a.x_m) * (x_m - a.x_m) + (y_m - a.y_m) * (y_m - a.y_m) + 1.0 + dz * dz);
    const double rssi =
        a.c_dbm - 10.0 * a.n * std::log10(d) - 15.0 * apart + offset_db + noise(rng);
    if (rssi < threshold_dbm) continue;
    scan.observations.push_back({Bssid(static_cast<int>(k)), "", std::round(rssi), 2437.0, 0.0});
  }
  return scan;
}

// The world the default likelihood assumes (scan_likelihood.h): 6 dB shadowing, half of its
// variance common to the readings of one scan (ρ = 0.5): 4.24 dB each.
inline constexpr double kHalfShadowingDb = 4.2426406871192848;

// A scan of that world: a common offset N(0, 4.24²) drawn for the scan, 4.24 dB per reading.
inline Scan SimulateCorrelated(const std::vector<TrueAp>& aps, double x_m, double y_m, int floor,
                               std::mt19937& rng) {
  std::normal_distribution<double> offset(0.0, kHalfShadowingDb);
  const double b = offset(rng);
  return Simulate(aps, x_m, y_m, floor, kHalfShadowingDb, rng, -90.0, b);
}

}  // namespace apmap::position::testing
