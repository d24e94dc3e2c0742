#include "apmap/locate/baselines.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "apmap/locate/grid.h"

namespace apmap::locate {

namespace {

// The indices of the count strongest rows, strongest first (Reading or Measurement rows).
// A bounded selection, O(N·count) time and O(count) memory: an AP can have millions of
// readings. `top` stays sorted by RSSI, descending; a later reading of equal RSSI never
// displaces an earlier one (ties by input order, as a stable sort would keep them).
template <class Row>
std::vector<std::size_t> StrongestIndices(std::span<const Row> rows, std::size_t count) {
  std::vector<std::size_t> top;
  if (count == 0) return top;
  top.reserve(count + 1);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double rssi = rows[i].rssi_dbm;
    if (top.size() == count && !(rssi > rows[top.back()].rssi_dbm)) continue;
    auto at = std::upper_bound(top.begin(), top.end(), rssi,
                               [&](double r, std::size_t k) { return r > rows[k].rssi_dbm; });
    top.insert(at, i);
    if (top.size() > count) top.pop_back();
  }
  return top;
}

template <class Row>
std::vector<Row> Strongest(std::span<const Row> rows, std::size_t count) {
  if (count == 0) return {};
  if (rows.size() <= count) return {rows.begin(), rows.end()};
  std::vector<Row> out;
  for (std::size_t k : StrongestIndices(rows, count)) out.push_back(rows[k]);
  return out;
}

}  // namespace

PointEstimate StrongestSample(std::span<const Reading> readings) {
  PointEstimate est;
  if (readings.empty()) return est;
  double best = readings.front().rssi_dbm;
  for (const Reading& m : readings) best = std::max(best, m.rssi_dbm);
  double sx = 0.0, sy = 0.0;
  int count = 0;
  for (const Reading& m : readings) {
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

PointEstimate WeightedCentroid(std::span<const Reading> readings) {
  PointEstimate est;
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (const Reading& m : readings) {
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

std::vector<Reading> StrongestReadings(std::span<const Reading> readings, std::size_t count) {
  return Strongest(readings, count);
}

std::vector<Measurement> StrongestReadings(std::span<const Measurement> measurements,
                                           std::size_t count) {
  return Strongest(measurements, count);
}

PointEstimate TopWeightedCentroid(std::span<const Reading> readings, std::size_t count) {
  return WeightedCentroid(StrongestReadings(readings, count));
}

PointEstimate BoundingBoxCentre(std::span<const Reading> readings) {
  PointEstimate est;
  if (readings.empty()) return est;
  const Box box = BoundingBox(readings);
  est.ok = true;
  est.x_m = 0.5 * (box.min_x_m + box.max_x_m);
  est.y_m = 0.5 * (box.min_y_m + box.max_y_m);
  return est;
}

PointEstimate StrongestSample(std::span<const Measurement> measurements) {
  return StrongestSample(ToReadings(measurements));
}

PointEstimate WeightedCentroid(std::span<const Measurement> measurements) {
  return WeightedCentroid(ToReadings(measurements));
}

PointEstimate TopWeightedCentroid(std::span<const Measurement> measurements, std::size_t count) {
  return TopWeightedCentroid(ToReadings(measurements), count);
}

PointEstimate BoundingBoxCentre(std::span<const Measurement> measurements) {
  return BoundingBoxCentre(ToReadings(measurements));
}

}  // namespace apmap::locate
