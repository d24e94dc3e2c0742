#include "apmap/locate/path_loss_pairs.h"

#include <cmath>

#include "apmap/locate/hygiene.h"

namespace apmap::locate {

KnownApPairs PairWithKnownAps(const std::vector<Measurement>& measurements,
                              const std::vector<KnownAp>& known) {
  std::map<std::string, KnownAp> by_bssid;
  for (const KnownAp& k : known) by_bssid[k.bssid] = k;
  KnownApPairs pairs;
  for (const Measurement& m : measurements) {
    const auto it = by_bssid.find(m.bssid);
    if (it == by_bssid.end() || !IsUsableMeasurement(m)) continue;
    const double d = std::hypot(m.x_m - it->second.x_m, m.y_m - it->second.y_m);
    if (!(d > 0.0)) continue;
    DistanceRssiPairs& ap = pairs.per_ap[m.bssid];
    ap.distance_m.push_back(d);
    ap.rssi_dbm.push_back(m.rssi_dbm);
    pairs.pooled.distance_m.push_back(d);
    pairs.pooled.rssi_dbm.push_back(m.rssi_dbm);
  }
  return pairs;
}

}  // namespace apmap::locate
