// One located AP (what aps.csv holds a row of) and the summary of a whole job.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/core/no_value.h"
#include "apmap/locate/grid.h"
#include "apmap/locate/method.h"
#include "apmap/locate/reading.h"

namespace apmap::locate {

struct ApResult {
  std::string bssid, ssid;
  int floor = 0;
  bool has_floor = false;
  bool has_position = false;
  double x_m = kNoValue, y_m = kNoValue;
  std::optional<Method> method;  // the method that produced the position; none without one
  double a_m2 = kNoValue, area95_m2 = kNoValue, r95_m = kNoValue;
  double c_dbm = kNoValue, n = kNoValue;  // fitted (joint) path-loss parameters
  std::size_t n_meas = 0;                 // measurements used
  std::uint32_t flags = 0;
  std::string note;           // e.g. why the joint fit fell back
  Grid grid;                  // when keep_grids (thesis/loglik: G or L; joint: profile L)
  std::vector<Reading> used;  // when keep_grids: the readings used
};

struct LocateSummary {
  std::vector<ApResult> aps;  // sorted by BSSID
  std::size_t measurements_in = 0;
  std::size_t measurements_unusable = 0;   // IsUsableMeasurement false (hygiene.h)
  std::size_t aps_nomap = 0;               // skipped `_nomap` APs
  std::map<int, double> site_c_prior_dbm;  // band (RadioBand) → prior C used (site prior)
};

}  // namespace apmap::locate
