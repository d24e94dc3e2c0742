#include "apmap/locate/bssid_readings.h"

#include "apmap/locate/hygiene.h"

namespace apmap::locate {

void BssidReadings::Add(const Measurement& m) {
  ++rows_;
  auto it = groups_.find(m.bssid);
  if (it == groups_.end()) it = groups_.try_emplace(m.bssid).first;
  Group& g = it->second;
  if (g.ssid.empty()) g.ssid = m.ssid;
  if (!IsUsableMeasurement(m)) {
    ++unusable_;
    g.bad_rssi = true;
    return;
  }
  g.usable.push_back(tables_.ToReading(m));
}

}  // namespace apmap::locate
