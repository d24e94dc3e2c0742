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

namespace apmap::locate {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct EstimatedAp {
  std::string bssid;
  double x_m = kNaN, y_m = kNaN;  // NaN: no position
  double a_m2 = kNaN, area95_m2 = kNaN, r95_m = kNaN;
};

struct KnownAp {
  std::string bssid;
  double x_m = 0.0, y_m = 0.0;
};

struct ApErrorRow {
  std::string bssid;
  double true_x_m = 0.0, true_y_m = 0.0;
  bool estimated = false;
  double est_x_m = kNaN, est_y_m = kNaN, error_m = kNaN;
  double a_m2 = kNaN, area95_m2 = kNaN, r95_m = kNaN;
  std::optional<bool> inside95;  // when r95 is known
};

struct ApEvaluation {
  std::vector<ApErrorRow> rows;  // in truth order
  std::size_t estimated = 0;     // truths with an estimate
  std::size_t missing = 0;       // truths without one
  double median_m = kNaN, p90_m = kNaN, max_m = kNaN, mean_m = kNaN;
  double inside95_fraction = kNaN;  // over rows with r95
  std::size_t with_r95 = 0;
  std::vector<double> sorted_errors_m;  // for CDF plots
};

ApEvaluation EvaluateAps(std::span<const EstimatedAp> estimates, std::span<const KnownAp> truth);

}  // namespace apmap::locate
