// The measurement vector of thesis §10.1.1, m_k = (I_k, R_k, x_k, y_k, e_k): one AP heard in one
// scan, placed at the dead-reckoned position of the phone when the scan completed, with the
// estimated position error e (§8.4). This is the interface between the phone side (nav) and
// the server side (locate); its file form is the measurement file (docs/formats.md).
#pragma once

#include <string>

namespace apmap {

struct Measurement {
  double t_s = 0.0;       // s: Unix epoch when the source log gives it, else since log start
  std::string bssid;      // I_k: lower-case, colon separated
  std::string ssid;       // may be empty
  double freq_mhz = 0.0;  // 0 when unknown
  double rssi_dbm = 0.0;  // R_k
  double x_m = 0.0;       // x_k, local frame (east-ish), m
  double y_m = 0.0;       // y_k, local frame (north-ish), m
  double e_m = 0.0;       // e_k ≥ 0, estimated position error, m
  int floor = 0;
  bool has_floor = false;
  std::string device;  // may be empty
};

}  // namespace apmap
