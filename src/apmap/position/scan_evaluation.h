// Scoring single-scan fixes against a walk's ground truth (issue 10, `eval-position
// --wifi-only`): every scan taken between the first and the last ground-truth point is
// positioned alone and compared with the truth interpolated linearly in time between the two
// points around it (MS ILC waypoints: the walker goes straight between them). Scans outside
// the truth's time span cannot be scored and are counted; scans LocateScan gives no fix for
// are counted too (they are not errors of a fix that exists).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "apmap/core/samples.h"
#include "apmap/position/scan_locator.h"

namespace apmap::position {

// The truth at t_s (linear between the bracketing points; truth in time order, ≥ 1 point);
// nullopt outside [first, last].
std::optional<TruthPoint> InterpolateTruth(const std::vector<TruthPoint>& truth, double t_s);

struct ScoredFix {
  double t_s = 0.0;
  Fix fix;
  double true_x_m = 0.0, true_y_m = 0.0;
  double error_m = 0.0;  // horizontal distance fix – truth, m
  bool inside = false;   // error ≤ r95
};

struct WalkScanEvaluation {
  std::vector<ScoredFix> fixes;   // in scan order
  std::size_t outside_truth = 0;  // scans before the first / after the last truth point
  std::size_t no_fix = 0;         // scans without a map AP
};

WalkScanEvaluation EvaluateScans(const ApMap& map, const std::vector<Scan>& scans,
                                 const std::vector<TruthPoint>& truth,
                                 const ScanSettings& settings = {});
// The same with any single-scan method (the kNN baseline: fingerprint_knn.h).
WalkScanEvaluation EvaluateScans(const std::function<Fix(const Scan&)>& locate,
                                 const std::vector<Scan>& scans,
                                 const std::vector<TruthPoint>& truth);

struct ErrorSummary {
  std::size_t points = 0;
  double median_m = 0.0, p90_m = 0.0, mean_m = 0.0;
  double coverage = 0.0;      // fraction with error ≤ r95; NaN when a fix has no r95 (kNN)
  double median_r95_m = 0.0;  // median r95 (how useful the radii are); NaN as coverage
};

// Pooled over the fixes given (0 points: all zero).
ErrorSummary Summarise(const std::vector<ScoredFix>& fixes);

}  // namespace apmap::position
