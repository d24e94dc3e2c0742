#include "apmap/position/scan_grouping.h"

#include <map>
#include <tuple>

namespace apmap::position {

std::vector<PositionedScan> GroupMeasurementsIntoScans(const std::vector<Measurement>& rows) {
  using Key = std::tuple<double, std::string, double, double, bool, int>;
  std::map<Key, PositionedScan> scans;
  for (const Measurement& m : rows) {
    const Key key{m.t_s, m.device, m.x_m, m.y_m, m.has_floor, m.has_floor ? m.floor : 0};
    PositionedScan& s = scans[key];
    if (s.scan.observations.empty()) {
      s.scan.t_s = m.t_s;
      s.x_m = m.x_m;
      s.y_m = m.y_m;
      s.floor = m.has_floor ? m.floor : 0;
      s.has_floor = m.has_floor;
      s.device = m.device;
    }
    s.scan.observations.push_back({m.bssid, m.ssid, m.rssi_dbm, m.freq_mhz, 0.0});
  }
  std::vector<PositionedScan> out;
  out.reserve(scans.size());
  for (auto& [key, scan] : scans) out.push_back(std::move(scan));
  return out;
}

}  // namespace apmap::position
