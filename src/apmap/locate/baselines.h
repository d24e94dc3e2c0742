// Baseline AP estimators, for comparison with the grid methods under the same interface:
//   strongest  the position of the strongest sample (ties: the mean of the tied positions);
//   centroid   RSSI-weighted centroid with Mozilla ichnaea's signal weight
//              w(s) = ((1/(s − 20)²)·10⁴)², s the RSSI in dBm (clamped to ≤ −1 dBm so that
//              invalid non-negative values cannot blow the weight up);
//   centroid10 the same weighted centroid of the 10 strongest readings only (ties at the 10th
//              by file order), the baseline of issue 8;
//   bbox       the centre of the bounding box of the positions (beaconDB's cheap estimate).
#pragma once

#include <span>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/locate/reading.h"

namespace apmap::locate {

struct PointEstimate {
  bool ok = false;  // false for no measurements
  double x_m = 0.0, y_m = 0.0;
};

PointEstimate StrongestSample(std::span<const Reading> readings);
double IchnaeaSignalWeight(double rssi_dbm);
PointEstimate WeightedCentroid(std::span<const Reading> readings);
PointEstimate TopWeightedCentroid(std::span<const Reading> readings, std::size_t count);
// The count strongest readings (ties by input order), the input of TopWeightedCentroid.
std::vector<Reading> StrongestReadings(std::span<const Reading> readings, std::size_t count);
std::vector<Measurement> StrongestReadings(std::span<const Measurement> measurements,
                                           std::size_t count);
PointEstimate BoundingBoxCentre(std::span<const Reading> readings);

// The same for Measurements (reading.h: converted, then the above).
PointEstimate StrongestSample(std::span<const Measurement> measurements);
PointEstimate WeightedCentroid(std::span<const Measurement> measurements);
PointEstimate TopWeightedCentroid(std::span<const Measurement> measurements, std::size_t count);
PointEstimate BoundingBoxCentre(std::span<const Measurement> measurements);

}  // namespace apmap::locate
