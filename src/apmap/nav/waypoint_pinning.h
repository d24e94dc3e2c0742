// Survey mode (`apmap track --pin-waypoints`): the dead-reckoned path corrected so that it
// passes through the walk's ground-truth waypoints w_0 … w_N (surveyed points the walker
// stood on at known times t_j).
//
// With p̂(t) the dead-reckoned position (linear in time between steps, held at the ends, as in
// trajectory_evaluation.h) and p̂_j = p̂(t_j), every position p at a time t in [t_j, t_{j+1}] is
// mapped by the similarity transform (rotation + scale + translation; in complex numbers)
//   p' = w_j + (p − p̂_j) · (w_{j+1} − w_j) / (p̂_{j+1} − p̂_j),
// the unique one that sends p̂_j → w_j and p̂_{j+1} → w_{j+1}: it removes the heading error and
// the step-length error of that segment, both of which are nearly constant over a few tens of
// metres. When the segment is degenerate (|p̂_{j+1} − p̂_j| < min_segment_m, e.g. standing) or
// the implied scale is outside [1/max_scale, max_scale] (a wrong step count, not a step-length
// error), the translation is blended linearly in time instead,
//   p' = p + (1 − f)(w_j − p̂_j) + f(w_{j+1} − p̂_{j+1}),  f = (t − t_j)/(t_{j+1} − t_j),
// which also passes through both waypoints. Before t_0 and after t_N: translated by w_0 − p̂_0
// and w_N − p̂_N. Either way p'(t_j) = w_j exactly.
//
// The error of a pinned position grows with the distance from the nearest waypoint, not from
// the start: e = ErrorModel::ErrorM(|t − t_k|, |p' − w_k|), k the waypoint nearest in time (the
// thesis' e(t, d), §8.4, restarted at every waypoint).
//
// Pure functions, no I/O.
#pragma once

#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/core/samples.h"
#include "apmap/nav/error_model.h"
#include "apmap/nav/pedestrian_tracker.h"
#include "apmap/nav/trajectory_evaluation.h"

namespace apmap::nav {

struct WaypointPinningSettings {
  double min_segment_m = 0.5;  // m, > 0: shorter dead-reckoned segments are not rotated
  double max_scale = 3.0;      // > 1: a larger implied scale is blended, not scaled
  ErrorModel error_model;      // e restarted at each waypoint
};

class WaypointPinning {
 public:
  // trajectory: the dead-reckoned positions in time order (ReplayResult::trajectory);
  // truth: the waypoints in time order. Needs at least one of each to do anything (otherwise
  // Apply is the identity and usable() is false).
  WaypointPinning(const std::vector<TimedPosition>& trajectory,
                  const std::vector<TruthPoint>& truth,
                  const WaypointPinningSettings& settings = {});

  bool usable() const { return usable_; }
  // The corrected position of the dead-reckoned position p at time t_s.
  Eigen::Vector2d Apply(double t_s, const Eigen::Vector2d& p) const;
  // e of a corrected position p_pinned at time t_s (see above).
  double ErrorM(double t_s, const Eigen::Vector2d& p_pinned) const;

 private:
  struct Segment {
    double t0_s, t1_s;
    Eigen::Vector2d p0, p1, w0, w1;
    bool similarity;
    double cos_s, sin_s;  // rotation · scale as a complex factor
  };
  WaypointPinningSettings settings_;
  std::vector<double> t_s_;
  std::vector<Eigen::Vector2d> w_;
  std::vector<Eigen::Vector2d> p_hat_;
  std::vector<Segment> segments_;
  bool usable_ = false;
};

// Applies the pinning to the trajectory points of the steps (positions and error_m) and to the
// measurements (x_m, y_m, e_m at their t_s). t_offset_s is added to nothing: all times must be
// in the same clock as the trajectory and the truth.
void PinToWaypoints(const WaypointPinning& pinning, std::vector<TrajectoryPoint>& steps,
                    std::vector<Measurement>& measurements);

}  // namespace apmap::nav
