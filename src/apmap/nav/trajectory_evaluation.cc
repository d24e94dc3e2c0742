#include "apmap/nav/trajectory_evaluation.h"

#include <algorithm>
#include <cmath>

#include "apmap/core/statistics.h"

namespace apmap::nav {

namespace {

// Linear interpolation of a time-sorted, non-empty track at t_s (held outside its span).
Eigen::Vector2d Interpolate(const std::vector<TimedPosition>& track, double t_s) {
  if (t_s <= track.front().t_s) return {track.front().x_m, track.front().y_m};
  if (t_s >= track.back().t_s) return {track.back().x_m, track.back().y_m};
  const auto it = std::upper_bound(track.begin(), track.end(), t_s,
                                   [](double t, const TimedPosition& p) { return t < p.t_s; });
  const TimedPosition& b = *it;
  const TimedPosition& a = *(it - 1);
  const double span = b.t_s - a.t_s;
  const double w = span > 0.0 ? (t_s - a.t_s) / span : 1.0;
  return {a.x_m + w * (b.x_m - a.x_m), a.y_m + w * (b.y_m - a.y_m)};
}

std::vector<TimedPosition> Sorted(const std::vector<TimedPosition>& track) {
  std::vector<TimedPosition> out(track);
  std::stable_sort(out.begin(), out.end(),
                   [](const TimedPosition& a, const TimedPosition& b) { return a.t_s < b.t_s; });
  return out;
}

}  // namespace

TrackEvaluation EvaluateTrack(const std::vector<TimedPosition>& trajectory_in,
                              const std::vector<TimedPosition>& truth_in,
                              const TrackEvaluationSettings& settings) {
  TrackEvaluation out;
  if (trajectory_in.empty() || truth_in.empty()) return out;
  const std::vector<TimedPosition> trajectory = Sorted(trajectory_in);
  const std::vector<TimedPosition> truth = Sorted(truth_in);
  const Eigen::Vector2d start(trajectory.front().x_m, trajectory.front().y_m);
  std::vector<double> errors;
  errors.reserve(truth.size());
  double sum = 0.0;
  double sum_sq = 0.0;
  for (const TimedPosition& tp : truth) {
    PositionErrorSample s;
    s.t_s = tp.t_s;
    s.t_since_start_s = tp.t_s - trajectory.front().t_s;
    s.estimate_m = Interpolate(trajectory, tp.t_s);
    s.truth_m = {tp.x_m, tp.y_m};
    s.error_m = (s.estimate_m - s.truth_m).norm();
    s.distance_from_start_m = (s.estimate_m - start).norm();
    out.errors.push_back(s);
    errors.push_back(s.error_m);
    sum += s.error_m;
    sum_sq += s.error_m * s.error_m;
    out.max_m = std::max(out.max_m, s.error_m);
  }
  const double n = static_cast<double>(errors.size());
  out.mean_m = sum / n;
  out.ate_m = std::sqrt(sum_sq / n);
  out.median_m = Quantile(errors, 0.5);
  out.p90_m = Quantile(errors, 0.9);

  // RTE over windows of Δ starting at each truth point.
  const double window = settings.rte_window_s > 0.0 ? settings.rte_window_s : 60.0;
  const double t_first = truth.front().t_s;
  const double t_last = truth.back().t_s;
  double rte_sq = 0.0;
  int windows = 0;
  auto add_window = [&](double t0, double t1) {
    const Eigen::Vector2d d_est = Interpolate(trajectory, t1) - Interpolate(trajectory, t0);
    const Eigen::Vector2d d_true = Interpolate(truth, t1) - Interpolate(truth, t0);
    rte_sq += (d_est - d_true).squaredNorm();
    ++windows;
  };
  if (t_last - t_first < window) {
    add_window(t_first, t_last);
  } else {
    for (const TimedPosition& tp : truth) {
      if (tp.t_s + window <= t_last) add_window(tp.t_s, tp.t_s + window);
    }
  }
  out.rte_windows = windows;
  out.rte_m = windows > 0 ? std::sqrt(rte_sq / windows) : 0.0;
  out.usable = true;
  return out;
}

ErrorModelFit FitErrorModel(const std::vector<PositionErrorSample>& samples) {
  ErrorModelFit fit;
  fit.samples = static_cast<int>(samples.size());
  Eigen::MatrixXd x(samples.size(), 3);
  Eigen::VectorXd y(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    x(row, 0) = 1.0;
    x(row, 1) = samples[i].t_since_start_s;
    x(row, 2) = samples[i].distance_from_start_m;
    y(row) = samples[i].error_m;
  }
  fit.summary = SolveLeastSquares(x, y);
  if (fit.summary.usable && fit.summary.coefficients.size() == 3) {
    fit.model.c_m = fit.summary.coefficients(0);
    fit.model.k1_mps = fit.summary.coefficients(1);
    fit.model.k2 = fit.summary.coefficients(2);
  }
  return fit;
}

}  // namespace apmap::nav
