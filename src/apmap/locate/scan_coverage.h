// Where the phones scanned, for negative information (thesis §11.2.4; the likelihood is in
// joint_model.h): the measurement file has no "scanned here, did not hear it" records, so the
// places scanned are taken to be the cell_m squares (per floor) where any BSSID was heard, and
// a BSSID's misses are those of them near its own readings where it never was.
#pragma once

#include <cstddef>
#include <map>
#include <span>
#include <tuple>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/locate/joint_model.h"
#include "apmap/locate/reading.h"

namespace apmap::locate {

class ScanCoverage {
 public:
  explicit ScanCoverage(double cell_m);  // cell_m > 0

  // Adds the places of these readings (any BSSID) on one floor (0 for unknown).
  void Add(std::span<const Reading> readings, int floor);
  // The same for measurements, each on its own floor.
  void Add(std::span<const Measurement> measurements);

  // The scanned cells on the floor of `own` (one BSSID, one floor) within margin_m of its
  // bounding box where it was never heard: at most max_misses, the nearest to its strongest
  // reading (they bound the AP best; far ones barely change any cell). Cell centres are the
  // mean positions of the readings in them.
  std::vector<MissPoint> MissesOf(std::span<const Reading> own, int floor, double margin_m,
                                  std::size_t max_misses) const;
  // The same for measurements, on the floor of the first.
  std::vector<MissPoint> MissesOf(std::span<const Measurement> own, double margin_m,
                                  std::size_t max_misses) const;

 private:
  using Key = std::tuple<int, long long, long long>;  // floor, cell x, cell y
  struct Cell {
    double sum_x = 0.0, sum_y = 0.0;
    std::size_t count = 0;
  };
  Key KeyOf(int floor, double x_m, double y_m) const;
  void AddPlace(int floor, double x_m, double y_m);

  double cell_m_;
  std::map<Key, Cell> cells_;
};

// The receivers' floor for the miss likelihood: the 1st percentile of the readings' RSSI (a few
// odd values aside, the weakest RSSI the phones report). NaN for no readings.
double ReceiverFloorDbm(std::vector<double> rssi_dbm);
double ReceiverFloorDbm(std::span<const Measurement> measurements);  // their RSSI

}  // namespace apmap::locate
