// Synthetic scenes for the locate tests: an AP at a known position, measurements on a walked
// pattern with RSSI from the path-loss model plus Gaussian shadowing (seeded).
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/radio/path_loss.h"

namespace apmap::locate::testing {

struct Scene {
  double ap_x_m = 0.0, ap_y_m = 0.0;
  radio::PathLossModel model{-30.0, 3.75};
  double shadowing_db = 4.0;
  double e_m = 0.0;
};

// count measurements uniformly in the box [x0, x1] × [y0, y1].
inline std::vector<Measurement> BoxMeasurements(const Scene& scene, double x0, double x1, double y0,
                                                double y1, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
  std::normal_distribution<double> noise(0.0, scene.shadowing_db);
  std::vector<Measurement> out;
  for (int k = 0; k < count; ++k) {
    Measurement m;
    m.t_s = k;
    m.bssid = "02:00:00:00:00:01";
    m.x_m = ux(rng);
    m.y_m = uy(rng);
    const double d = std::hypot(m.x_m - scene.ap_x_m, m.y_m - scene.ap_y_m);
    m.rssi_dbm = std::round(scene.model.RssiAtDistance(std::max(d, 0.5)) + noise(rng));
    m.e_m = scene.e_m;
    out.push_back(m);
  }
  return out;
}

}  // namespace apmap::locate::testing
