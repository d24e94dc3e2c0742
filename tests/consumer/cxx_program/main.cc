// A C++ program over an installed apmap (tests/consumer/run.sh): find_package(apmap) →
// apmap::locate. One AP at (12, 7) m, heard noise-free (log-distance model C = −35 dBm,
// n = 2.8, radio/path_loss.h) at 24 points of a 30 m × 20 m walk around it, is located with
// the joint (x, y, C, n) fit, which runs Ceres. Prints the estimate rounded to 0.1 m; run.sh
// compares it with expected_cxx.txt. Exit 1 when the estimate is more than 0.5 m off.
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/locate/ap_locator.h"
#include "apmap/locate/method.h"
#include "apmap/radio/path_loss.h"

int main() {
  const double ap_x_m = 12.0, ap_y_m = 7.0;
  const apmap::radio::PathLossModel model{.c_dbm = -35.0, .n = 2.8};
  std::vector<apmap::Measurement> measurements;
  for (int i = 0; i < 24; ++i) {  // the rectangle's perimeter, every 4 m, starting at (0, 0)
    const double s = 4.0 * i;
    const double x = s < 30 ? s : s < 50 ? 30 : s < 80 ? 80 - s : 0;
    const double y = s < 30 ? 0 : s < 50 ? s - 30 : s < 80 ? 20 : 100 - s;
    apmap::Measurement m;
    m.t_s = i;
    m.bssid = "aa:bb:cc:dd:ee:01";
    m.x_m = x;
    m.y_m = y;
    m.e_m = 1.0;
    m.rssi_dbm = model.RssiAtDistance(std::hypot(x - ap_x_m, y - ap_y_m));
    measurements.push_back(m);
  }
  apmap::locate::LocateSettings settings;
  settings.method = apmap::locate::Method::kJoint;
  settings.threads = 1;
  settings.Validate();
  const apmap::locate::LocateSummary summary =
      apmap::locate::LocateAccessPoints(measurements, settings);
  if (summary.aps.size() != 1 || !summary.aps[0].has_position) {
    std::fprintf(stderr, "cxx consumer: no position\n");
    return 1;
  }
  const apmap::locate::ApResult& ap = summary.aps[0];
  const std::string_view method = apmap::locate::MethodName(settings.method);
  std::printf("%s located by %.*s at %.1f %.1f m from %zu measurements\n", ap.bssid.c_str(),
              static_cast<int>(method.size()), method.data(), ap.x_m, ap.y_m, ap.n_meas);
  return std::hypot(ap.x_m - ap_x_m, ap.y_m - ap_y_m) <= 0.5 ? 0 : 1;
}
