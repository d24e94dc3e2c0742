#include "apmap/nav/walk_evaluation.h"

#include <algorithm>
#include <cmath>

#include "apmap/core/statistics.h"
#include "apmap/nav/replay.h"

namespace apmap::nav {
namespace {

std::vector<TimedPosition> ToTimed(const std::vector<TruthPoint>& truth) {
  std::vector<TimedPosition> out;
  out.reserve(truth.size());
  for (const auto& p : truth) out.push_back({p.t_s, p.x_m, p.y_m});
  return out;
}

}  // namespace

WalkEvaluation EvaluateWalk(const RecordedWalk& walk, NavigatorSettings settings) {
  const StartPose start = StartPoseFromTruth(walk.truth);
  settings.tracker.start_position_m = start.position_m;
  settings.tracker.start_heading_rad = start.heading_rad;
  ReplayResult run =
      ReplayNavigator(settings, walk.accel, walk.gyro, walk.mag, walk.wifi, walk.rotation_vector);
  WalkEvaluation result;
  result.evaluation = EvaluateTrack(run.trajectory, ToTimed(walk.truth));
  result.trajectory = std::move(run.trajectory);
  return result;
}

std::vector<WalkEvaluation> EvaluateWalks(const std::vector<RecordedWalk>& walks,
                                          const NavigatorSettings& settings) {
  std::vector<WalkEvaluation> results;
  results.reserve(walks.size());
  for (const RecordedWalk& walk : walks) results.push_back(EvaluateWalk(walk, settings));
  return results;
}

std::vector<double> PooledErrors(const std::vector<WalkEvaluation>& walks) {
  std::vector<double> errors;
  for (const auto& w : walks) {
    for (const auto& e : w.evaluation.errors) errors.push_back(e.error_m);
  }
  return errors;
}

PooledTrackError PoolTrackErrors(const std::vector<WalkEvaluation>& walks) {
  const std::vector<double> errors = PooledErrors(walks);
  PooledTrackError pooled;
  pooled.points = errors.size();
  pooled.median_m = Quantile(errors, 0.5);
  pooled.p90_m = Quantile(errors, 0.9);
  if (errors.empty()) return pooled;
  pooled.max_m = *std::max_element(errors.begin(), errors.end());
  double sum_of_squares = 0.0;
  for (const double e : errors) sum_of_squares += e * e;
  pooled.ate_m = std::sqrt(sum_of_squares / static_cast<double>(errors.size()));
  return pooled;
}

ErrorModelFit FitErrorModelOverWalks(const std::vector<WalkEvaluation>& walks) {
  std::vector<PositionErrorSample> samples;
  for (const auto& w : walks) {
    samples.insert(samples.end(), w.evaluation.errors.begin(), w.evaluation.errors.end());
  }
  return FitErrorModel(samples);
}

}  // namespace apmap::nav
