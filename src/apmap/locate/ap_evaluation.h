// Comparing AP estimates with known positions (thesis Table 10.1: true and estimated
// position, error, A): per-AP errors, their median / 90th percentile / maximum, and how often
// the truth lies inside the 95 % credible region. The region is summarised by its
// equivalent radius r95 (the disc of the region's area), so "inside" means error ≤ r95 — exact
// for a round region, an approximation otherwise.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "apmap/core/no_value.h"

namespace apmap::locate {

struct EstimatedAp {
  std::string bssid;
  double x_m = kNoValue, y_m = kNoValue;  // NaN: no position
  double a_m2 = kNoValue, area95_m2 = kNoValue, r95_m = kNoValue;
};

struct KnownAp {
  std::string bssid;
  double x_m = 0.0, y_m = 0.0;
};

struct ApErrorRow {
  std::string bssid;
  double true_x_m = 0.0, true_y_m = 0.0;
  bool estimated = false;
  double est_x_m = kNoValue, est_y_m = kNoValue, error_m = kNoValue;
  double a_m2 = kNoValue, area95_m2 = kNoValue, r95_m = kNoValue;
  std::optional<bool> inside95;  // when r95 is known
};

struct ApEvaluation {
  std::vector<ApErrorRow> rows;  // in truth order
  std::size_t estimated = 0;     // truths with an estimate
  std::size_t missing = 0;       // truths without one
  double median_m = kNoValue, p90_m = kNoValue, max_m = kNoValue, mean_m = kNoValue;
  double inside95_fraction = kNoValue;  // over rows with r95
  std::size_t with_r95 = 0;
  std::vector<double> sorted_errors_m;  // for CDF plots
};

ApEvaluation EvaluateAps(std::span<const EstimatedAp> estimates, std::span<const KnownAp> truth);

}  // namespace apmap::locate
