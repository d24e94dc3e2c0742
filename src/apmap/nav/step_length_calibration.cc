#include "apmap/nav/step_length_calibration.h"

#include <cmath>
#include <limits>
#include <map>

#include "apmap/nav/replay.h"

namespace apmap::nav {

NavigatorSettings WithStepScale(NavigatorSettings settings, double scale) {
  StepLengthSettings& s = settings.tracker.step_length;
  if (s.model == StepLengthSettings::Model::kConstant) {
    s.constant_m = scale;
  } else {
    s.weinberg_k = scale;
  }
  return settings;
}

StepScaleSums StepScaleSumsOf(const RecordedWalk& walk, NavigatorSettings settings) {
  StepScaleSums sums;
  if (walk.truth.size() < 2) return sums;
  settings = WithStepScale(settings, 1.0);
  settings.tracker.step_length.min_m = 0.01;
  settings.tracker.step_length.max_m = 100.0;
  const ReplayResult run =
      ReplayNavigator(settings, walk.accel, walk.gyro, walk.mag, walk.wifi, walk.rotation_vector);
  for (std::size_t j = 1; j < walk.truth.size(); ++j) {
    sums.truth_length_m += std::hypot(walk.truth[j].x_m - walk.truth[j - 1].x_m,
                                      walk.truth[j].y_m - walk.truth[j - 1].y_m);
  }
  const double t0 = walk.truth.front().t_s;
  const double t1 = walk.truth.back().t_s;
  for (const TrajectoryPoint& p : run.steps) {
    if (p.t_s > t0 && p.t_s <= t1) sums.model_length_m += p.step_length_m;
  }
  return sums;
}

double StepScale(const StepScaleSums& sums) {
  if (!(sums.model_length_m > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return sums.truth_length_m / sums.model_length_m;
}

std::vector<double> LeaveOneOutStepScales(const std::vector<RecordedWalk>& walks,
                                          const NavigatorSettings& settings) {
  std::vector<StepScaleSums> each;
  std::map<std::string, StepScaleSums> by_device;
  std::map<std::string, int> count;
  StepScaleSums all;
  for (const RecordedWalk& w : walks) {
    each.push_back(StepScaleSumsOf(w, settings));
    StepScaleSums& d = by_device[w.device];
    d.truth_length_m += each.back().truth_length_m;
    d.model_length_m += each.back().model_length_m;
    ++count[w.device];
    all.truth_length_m += each.back().truth_length_m;
    all.model_length_m += each.back().model_length_m;
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < walks.size(); ++i) {
    const bool alone = count[walks[i].device] < 2;
    const StepScaleSums& pool = alone ? all : by_device[walks[i].device];
    out.push_back(StepScale({pool.truth_length_m - each[i].truth_length_m,
                             pool.model_length_m - each[i].model_length_m}));
  }
  return out;
}

}  // namespace apmap::nav
