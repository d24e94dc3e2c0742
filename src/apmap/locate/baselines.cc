#include "apmap/locate/baselines.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "apmap/locate/grid.h"

namespace apmap::locate {

PointEstimate StrongestSample(std::span<const Measurement> measurements) {
  PointEstimate est;
  if (measurements.empty()) return est;
  double best = measurements.front().rssi_dbm;
  for (const Measurement& m : measurements) best = std::max(best, m.rssi_dbm);
  double sx = 0.0, sy = 0.0;
  int count = 0;
  for (const Measurement& m : measurements) {
    if (m.rssi_dbm == best) {
      sx += m.x_m;
      sy += m.y_m;
      ++count;
    }
  }
  est.ok = true;
  est.x_m = sx / count;
  est.y_m = sy / count;
  return est;
}

double IchnaeaSignalWeight(double rssi_dbm) {
  const double s = std::min(rssi_dbm, -1.0);
  const double inner = 1.0 / ((s - 20.0) * (s - 20.0)) * 1e4;
  return inner * inner;
}

PointEstimate WeightedCentroid(std::span<const Measurement> measurements) {
  PointEstimate est;
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (const Measurement& m : measurements) {
    const double w = IchnaeaSignalWeight(m.rssi_dbm);
    sw += w;
    sx += w * m.x_m;
    sy += w * m.y_m;
  }
  if (!(sw > 0.0)) return est;
  est.ok = true;
  est.x_m = sx / sw;
  est.y_m = sy / sw;
  return est;
}

std::vector<Measurement> StrongestReadings(std::span<const Measurement> measurements,
                                           std::size_t count) {
  // A bounded selection, O(N·count) time and O(count) memory: an AP can have millions of
  // readings. `top` stays sorted by RSSI, descending; a later reading of equal RSSI never
  // displaces an earlier one (ties by input order, as a stable sort would keep them).
  if (count == 0) return {};
  if (measurements.size() <= count) return {measurements.begin(), measurements.end()};
  std::vector<std::size_t> top;
  top.reserve(count + 1);
  for (std::size_t i = 0; i < measurements.size(); ++i) {
    const double rssi = measurements[i].rssi_dbm;
    if (top.size() == count && !(rssi > measurements[top.back()].rssi_dbm)) continue;
    auto at = std::upper_bound(top.begin(), top.end(), rssi, [&](double r, std::size_t k) {
      return r > measurements[k].rssi_dbm;
    });
    top.insert(at, i);
    if (top.size() > count) top.pop_back();
  }
  std::vector<Measurement> out;
  out.reserve(top.size());
  for (std::size_t k : top) out.push_back(measurements[k]);
  return out;
}

PointEstimate TopWeightedCentroid(std::span<const Measurement> measurements, std::size_t count) {
  return WeightedCentroid(StrongestReadings(measurements, count));
}

PointEstimate BoundingBoxCentre(std::span<const Measurement> measurements) {
  PointEstimate est;
  if (measurements.empty()) return est;
  const Box box = BoundingBox(measurements);
  est.ok = true;
  est.x_m = 0.5 * (box.min_x_m + box.max_x_m);
  est.y_m = 0.5 * (box.min_y_m + box.max_y_m);
  return est;
}

}  // namespace apmap::locate
