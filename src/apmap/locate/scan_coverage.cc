#include "apmap/locate/scan_coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>

#include "apmap/locate/grid.h"

namespace apmap::locate {

ScanCoverage::ScanCoverage(double cell_m) : cell_m_(cell_m) {
  if (!(cell_m > 0.0)) throw std::invalid_argument("ScanCoverage: cell_m > 0 required");
}

ScanCoverage::Key ScanCoverage::KeyOf(int floor, double x_m, double y_m) const {
  return {floor, CellKey(x_m, cell_m_), CellKey(y_m, cell_m_)};
}

void ScanCoverage::AddPlace(int floor, double x_m, double y_m) {
  Cell& c = cells_[KeyOf(floor, x_m, y_m)];
  c.sum_x += x_m;
  c.sum_y += y_m;
  ++c.count;
}

void ScanCoverage::Add(std::span<const Reading> readings, int floor) {
  for (const Reading& r : readings) AddPlace(floor, r.x_m, r.y_m);
}

void ScanCoverage::Add(std::span<const Measurement> measurements) {
  for (const Measurement& m : measurements) AddPlace(m.has_floor ? m.floor : 0, m.x_m, m.y_m);
}

std::vector<MissPoint> ScanCoverage::MissesOf(std::span<const Measurement> own, double margin_m,
                                              std::size_t max_misses) const {
  if (own.empty()) return {};
  const int floor = own.front().has_floor ? own.front().floor : 0;
  return MissesOf(ToReadings(own), floor, margin_m, max_misses);
}

std::vector<MissPoint> ScanCoverage::MissesOf(std::span<const Reading> own, int floor,
                                              double margin_m, std::size_t max_misses) const {
  std::vector<MissPoint> misses;
  if (own.empty()) return misses;
  std::set<Key> heard;
  for (const Reading& m : own) heard.insert(KeyOf(floor, m.x_m, m.y_m));
  const Box box = BoundingBox(own);
  constexpr long long kLowest = std::numeric_limits<long long>::min();
  const auto first = cells_.lower_bound({floor, kLowest, kLowest});
  for (auto it = first; it != cells_.end() && std::get<0>(it->first) == floor; ++it) {
    const double x = it->second.sum_x / static_cast<double>(it->second.count);
    const double y = it->second.sum_y / static_cast<double>(it->second.count);
    if (x < box.min_x_m - margin_m || x > box.max_x_m + margin_m || y < box.min_y_m - margin_m ||
        y > box.max_y_m + margin_m || heard.contains(it->first)) {
      continue;
    }
    misses.push_back({x, y});
  }
  if (misses.size() <= max_misses) return misses;
  const Reading& strongest =
      *std::max_element(own.begin(), own.end(),
                        [](const Reading& a, const Reading& b) { return a.rssi_dbm < b.rssi_dbm; });
  const auto d2 = [&](const MissPoint& p) {
    return (p.x - strongest.x_m) * (p.x - strongest.x_m) +
           (p.y - strongest.y_m) * (p.y - strongest.y_m);
  };
  std::nth_element(misses.begin(), misses.begin() + static_cast<std::ptrdiff_t>(max_misses),
                   misses.end(), [&](const MissPoint& a, const MissPoint& b) {
                     const double da = d2(a), db = d2(b);
                     return da < db || (da == db && (a.x < b.x || (a.x == b.x && a.y < b.y)));
                   });
  misses.resize(max_misses);
  return misses;
}

double ReceiverFloorDbm(std::span<const Measurement> measurements) {
  std::vector<double> rssi;
  rssi.reserve(measurements.size());
  for (const Measurement& m : measurements) rssi.push_back(m.rssi_dbm);
  return ReceiverFloorDbm(std::move(rssi));
}

double ReceiverFloorDbm(std::vector<double> rssi) {
  if (rssi.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto k = static_cast<std::ptrdiff_t>(0.01 * static_cast<double>(rssi.size() - 1));
  std::nth_element(rssi.begin(), rssi.begin() + k, rssi.end());
  return rssi[static_cast<std::size_t>(k)];
}

}  // namespace apmap::locate
