#include "apmap/nav/map_rotation.h"

#include <cmath>

namespace apmap::nav {

MapRotationSums MapRotationSumsOf(const WalkEvaluation& walk, double min_segment_m) {
  MapRotationSums sums;
  const auto& e = walk.evaluation.errors;
  for (std::size_t j = 1; j < e.size(); ++j) {
    const Eigen::Vector2d truth = e[j].truth_m - e[j - 1].truth_m;
    const Eigen::Vector2d estimate = e[j].estimate_m - e[j - 1].estimate_m;
    const double w = truth.norm();
    if (!(w >= min_segment_m) || estimate.norm() < 1e-9) continue;
    const double d =
        std::atan2(truth.x() * estimate.y() - truth.y() * estimate.x(), truth.dot(estimate));
    sums.sin_sum += w * std::sin(d);
    sums.cos_sum += w * std::cos(d);
    ++sums.segments;
  }
  return sums;
}

double MapRotationRad(const MapRotationSums& sums) {
  if (sums.segments == 0) return 0.0;
  return std::atan2(sums.sin_sum, sums.cos_sum);
}

std::vector<double> LeaveOneOutRotations(const std::vector<WalkEvaluation>& walks,
                                         double min_segment_m) {
  std::vector<MapRotationSums> each;
  MapRotationSums all;
  for (const auto& w : walks) {
    each.push_back(MapRotationSumsOf(w, min_segment_m));
    all.sin_sum += each.back().sin_sum;
    all.cos_sum += each.back().cos_sum;
    all.segments += each.back().segments;
  }
  std::vector<double> out;
  for (const auto& s : each) {
    out.push_back(MapRotationRad(
        {all.sin_sum - s.sin_sum, all.cos_sum - s.cos_sum, all.segments - s.segments}));
  }
  return out;
}

AbsoluteHeadingEvaluation EvaluateWalksAbsoluteHeading(const std::vector<RecordedWalk>& walks,
                                                       NavigatorSettings settings,
                                                       HeadingReference reference,
                                                       double min_segment_m) {
  settings.tracker.orientation.heading_reference = HeadingReference::kAbsolute;
  settings.tracker.orientation.local_rotation_rad = 0.0;
  AbsoluteHeadingEvaluation out;
  out.rotation_rad = LeaveOneOutRotations(EvaluateWalks(walks, settings), min_segment_m);
  settings.tracker.orientation.heading_reference = reference;
  for (std::size_t i = 0; i < walks.size(); ++i) {
    settings.tracker.orientation.local_rotation_rad = out.rotation_rad[i];
    out.walks.push_back(EvaluateWalk(walks[i], settings));
  }
  return out;
}

}  // namespace apmap::nav
