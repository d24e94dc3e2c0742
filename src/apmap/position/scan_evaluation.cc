#include "apmap/position/scan_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "apmap/core/statistics.h"

namespace apmap::position {

std::optional<TruthPoint> InterpolateTruth(const std::vector<TruthPoint>& truth, double t_s) {
  if (truth.empty() || t_s < truth.front().t_s || t_s > truth.back().t_s) return std::nullopt;
  const auto after = std::lower_bound(truth.begin(), truth.end(), t_s,
                                      [](const TruthPoint& p, double t) { return p.t_s < t; });
  if (after == truth.begin()) return *after;
  const TruthPoint& b = *after;
  const TruthPoint& a = *(after - 1);
  const double span_s = b.t_s - a.t_s;
  const double w = span_s > 0.0 ? (t_s - a.t_s) / span_s : 1.0;
  TruthPoint p = b;
  p.t_s = t_s;
  p.x_m = a.x_m + w * (b.x_m - a.x_m);
  p.y_m = a.y_m + w * (b.y_m - a.y_m);
  return p;
}

WalkScanEvaluation EvaluateScans(const ApMap& map, const std::vector<Scan>& scans,
                                 const std::vector<TruthPoint>& truth,
                                 const ScanSettings& settings) {
  ScanLocator locator(map, settings);
  return EvaluateScans([&locator](const Scan& scan) { return locator.Locate(scan); }, scans, truth);
}

WalkScanEvaluation EvaluateScans(const std::function<Fix(const Scan&)>& locate,
                                 const std::vector<Scan>& scans,
                                 const std::vector<TruthPoint>& truth) {
  WalkScanEvaluation out;
  for (const Scan& scan : scans) {
    const std::optional<TruthPoint> at = InterpolateTruth(truth, scan.t_s);
    if (!at) {
      ++out.outside_truth;
      continue;
    }
    ScoredFix s;
    s.t_s = scan.t_s;
    s.fix = locate(scan);
    if (!s.fix.ok) {
      ++out.no_fix;
      continue;
    }
    s.true_x_m = at->x_m;
    s.true_y_m = at->y_m;
    s.error_m = std::hypot(s.fix.x_m - at->x_m, s.fix.y_m - at->y_m);
    s.inside = s.error_m <= s.fix.r95_m;
    out.fixes.push_back(s);
  }
  return out;
}

ErrorSummary Summarise(const std::vector<ScoredFix>& fixes) {
  ErrorSummary s;
  s.points = fixes.size();
  if (fixes.empty()) return s;
  std::vector<double> errors, radii;
  std::size_t inside = 0;
  double sum = 0.0;
  bool every_radius = true;
  for (const ScoredFix& f : fixes) {
    errors.push_back(f.error_m);
    radii.push_back(f.fix.r95_m);
    sum += f.error_m;
    inside += f.inside ? 1 : 0;
    every_radius = every_radius && std::isfinite(f.fix.r95_m);
  }
  s.median_m = Quantile(errors, 0.5);
  s.p90_m = Quantile(errors, 0.9);
  s.mean_m = sum / static_cast<double>(fixes.size());
  s.coverage = every_radius ? static_cast<double>(inside) / static_cast<double>(fixes.size())
                            : std::numeric_limits<double>::quiet_NaN();
  s.median_r95_m = every_radius ? Quantile(radii, 0.5) : std::numeric_limits<double>::quiet_NaN();
  return s;
}

}  // namespace apmap::position
