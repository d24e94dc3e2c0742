// (distance, RSSI) pairs of measurements of access points at known positions, per AP and
// pooled: the data of the path-loss fit of thesis §9.2.2, Table 9.1 (radio/path_loss.h;
// `apmap fit-pathloss`).
//
// A measurement m of an AP with a known position p_ap gives d = |(m.x, m.y) − p_ap| (2-D,
// local metres) and R = m.rssi_dbm. Measurements of unknown APs, unusable ones (hygiene.h
// IsUsableMeasurement: non-finite or RSSI ≥ 0 dBm) and those at d = 0 are left out. When a
// BSSID is listed twice among the known APs, the last position wins.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/locate/ap_evaluation.h"

namespace apmap::locate {

struct DistanceRssiPairs {
  std::vector<double> distance_m;  // d > 0, m
  std::vector<double> rssi_dbm;    // R, dBm; same length
};

struct KnownApPairs {
  std::map<std::string, DistanceRssiPairs> per_ap;  // by BSSID; only APs with pairs
  DistanceRssiPairs pooled;                         // all pairs, in measurement order
};

KnownApPairs PairWithKnownAps(const std::vector<Measurement>& measurements,
                              const std::vector<KnownAp>& known);

}  // namespace apmap::locate
