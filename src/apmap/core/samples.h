// Timestamped sensor samples as the library layers consume them, whatever log they came from.
// Units are SI and fixed per kind: accelerometer specific force in m/s², gyroscope angular
// rate in rad/s, magnetometer flux density in µT, all in the body frame of thesis §2.5
// (x right, y up the screen, z out of the screen — Android's sensor frame).
// t_s is seconds since the start of the log (double; a log's Unix epoch offset is kept apart).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace apmap {

struct Vec3Sample {
  double t_s = 0.0;
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
};

// One access point heard in one scan.
struct WifiObservation {
  std::string bssid;  // lower-case, colon separated ("04:40:a9:a1:6b:73")
  std::string ssid;   // may be empty (hidden network)
  double rssi_dbm = 0.0;
  double freq_mhz = 0.0;  // 0 when unknown
  // s between the AP's last sighting and the scan's record time (Android caches results of
  // earlier scans: in the MS ILC logs ~30 % of rows are 5-30 s old); 0 when the log lacks it.
  double age_s = 0.0;
};

// One completed WiFi scan (thesis §10.1.1: ~1.5 s per scan on the thesis' phone).
struct WifiScan {
  double t_s = 0.0;  // time the scan completed (the log's record time)
  std::vector<WifiObservation> observations;
};

// A ground-truth position (MS ILC waypoint, IPIN POSI landmark), local east/north metres.
struct TruthPoint {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  int floor = 0;
  bool has_floor = false;
};

// Cumulative step counts at a time (Oxford step-counter data set).
struct StepCountTruth {
  double t_s = 0.0;
  long steps_ground_truth = 0;
  long steps_reference_algorithm = 0;  // the data set authors' own algorithm
};

}  // namespace apmap
