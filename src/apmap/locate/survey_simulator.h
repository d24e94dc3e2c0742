// Simulation of the thesis' AP-localisation test (§10.2): an office like Figure 10.2 with six
// APs at the true positions of Table 10.1 — AP1–AP4 inside the walked area, AP5 and AP6 outside
// it, seen through the atrium around (92, 70) — two keycard entrances, nine desks at random
// corridor crossings, and routes entrance → desk → point of interest → desk, each walked twice
// (18 walks). A WiFi scan every 1.5 s (§10.1.1) gives one measurement per AP heard.
//
// Radio: R = C_ap − 10·n·log10 d − shadowing, with per-direction attenuation: n rises by
// extra_n toward an AP's obstructed sector (AP1: thick walls to its east, §10.2.2) and drops
// by atrium_n_drop when the path crosses the atrium (line of sight over long distances);
// log-normal shadowing (Gaussian in dB), 1 dB quantisation, nothing below the sensitivity.
// Positions: the dead-reckoned position drifts from the truth by a per-walk heading error and
// step-length scale error plus a random walk, and the measurement carries the thesis' error
// model e(t, d) = −0.2398 + 0.0152·t + 0.1081·d (8.4.1), t since the walk's start, d the
// distance from the start point (clamped to ≥ 0.1 m).
#pragma once

#include <string>
#include <vector>

#include "apmap/core/measurement.h"

namespace apmap::locate {

struct SurveySettings {
  unsigned seed = 2011;
  double scan_period_s = 1.5;
  double walk_speed_mps = 1.3;
  double shadowing_db = 4.0;
  double sensitivity_dbm = -95.0;
  double heading_error_std_rad = 0.05;  // per walk
  double scale_error_std = 0.03;        // per walk, fraction of distance
  double random_walk_mps = 0.015;       // position random walk, m per √s·… (see .cc)
  double atrium_n_drop = 0.5;           // n lower by this across the atrium (line of sight)
  int repeats = 2;                      // each route walked by both authors
};

struct SurveyAp {
  std::string name;  // AP1 … AP6
  std::string bssid;
  double x_m = 0.0, y_m = 0.0;
};

struct Survey {
  std::vector<Measurement> measurements;
  std::vector<SurveyAp> aps;
  int walks = 0;
};

Survey SimulateSurvey(const SurveySettings& settings);

}  // namespace apmap::locate
