// Accuracy of a dead-reckoned trajectory against ground-truth points, and the least-squares
// fit of the error model of thesis §8.4 over many walks. Pure functions, no I/O.
//
// Position error at truth point j: ε_j = |p̂(t_j) − p_j|, with p̂ the trajectory linearly
// interpolated in time (held at its first/last point outside its time span).
//   ATE (absolute trajectory error, RoNIN, Herath et al. 2020):  sqrt(mean_j ε_j²), with NO
//       alignment: the start position and heading are given, so a rotated or shifted
//       trajectory is an error, not a nuisance to fit away.
//   RTE (relative trajectory error): for every truth point j with t_j + Δ ≤ t_last,
//       δ_j = |(p̂(t_j + Δ) − p̂(t_j)) − (p(t_j + Δ) − p(t_j))|, the truth p(t) linearly
//       interpolated between truth points; RTE = sqrt(mean_j δ_j²). Δ = 60 s (RoNIN); a walk
//       shorter than Δ uses one window from the first to the last truth point.
// The error-model fit regresses ε on (1, t, d), t the time since the trajectory start and
// d = |p̂(t) − p̂(t_start)| the estimated distance from the start (§8.4), with
// SolveLeastSquares; the result is returned with its summary (never throws).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "apmap/core/least_squares.h"
#include "apmap/nav/error_model.h"

namespace apmap::nav {

struct TimedPosition {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
};

struct PositionErrorSample {
  double t_s = 0.0;                    // truth time
  double t_since_start_s = 0.0;        // t_s − first trajectory time
  double error_m = 0.0;                // ε
  double distance_from_start_m = 0.0;  // d = |p̂(t) − p̂(t_start)|
  Eigen::Vector2d estimate_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d truth_m = Eigen::Vector2d::Zero();
};

struct TrackEvaluationSettings {
  double rte_window_s = 60.0;  // Δ, s, > 0
};

struct TrackEvaluation {
  std::vector<PositionErrorSample> errors;  // one per truth point
  double mean_m = 0.0;
  double median_m = 0.0;
  double p90_m = 0.0;
  double max_m = 0.0;
  double ate_m = 0.0;
  double rte_m = 0.0;
  int rte_windows = 0;
  bool usable = false;  // false when the trajectory or the truth is empty
};

// trajectory and truth in time order (not required strictly; they are sorted copies inside).
TrackEvaluation EvaluateTrack(const std::vector<TimedPosition>& trajectory,
                              const std::vector<TimedPosition>& truth,
                              const TrackEvaluationSettings& settings = {});

struct ErrorModelFit {
  ErrorModel model;  // c, k1, k2 (thesis values when unusable)
  LeastSquaresSummary summary;
  int samples = 0;
};

ErrorModelFit FitErrorModel(const std::vector<PositionErrorSample>& samples);

}  // namespace apmap::nav
