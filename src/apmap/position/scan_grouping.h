// Scans from measurement vectors (thesis §10.1.1): `apmap track` writes one row per (scan, AP),
// all rows of one scan with the same t_s and the same dead-reckoned place. Grouping them back
// gives the scans a phone made, each with the position the file claims for it (the survey's
// estimate, or the truth in a simulated file) — the input of LocateScan and its evaluation.
#pragma once

#include <string>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/position/scan_locator.h"

namespace apmap::position {

struct PositionedScan {
  Scan scan;                    // t_s and the readings (age 0: the file does not keep it)
  double x_m = 0.0, y_m = 0.0;  // the position the measurements carry, local frame, m
  int floor = 0;
  bool has_floor = false;
  std::string device;
};

// Rows with equal (device, t_s, x_m, y_m, floor) form one scan; scans come out in time order
// (ties: device, then position), readings in the order of the input rows.
std::vector<PositionedScan> GroupMeasurementsIntoScans(const std::vector<Measurement>& rows);

}  // namespace apmap::position
