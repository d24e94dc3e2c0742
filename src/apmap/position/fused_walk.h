// A whole recorded walk through the particle filter, and its score against the walk's ground
// truth (issue 10: `apmap position`, `apmap eval-position` without --wifi-only).
//
// FuseWalk merges the dead-reckoned steps and the WiFi scans in time order (a step before a
// scan of the same time, as nav/replay.h orders them) and streams them into the filter, so the
// result is exactly what the phone would have computed step by step. The trajectory holds one
// point after every step and after every scan the filter used, once it is initialised (an
// unknown start has no point before its first scan with a map AP).
//
// EvaluateFusedWalk scores every ground-truth point but the first (the first is where a known
// start begins, so it says nothing): the trajectory is interpolated linearly in time between
// the two points around it (after the last point: the last point); truth before the first
// point cannot be scored and is counted.
#pragma once

#include <cstddef>
#include <vector>

#include "apmap/core/samples.h"
#include "apmap/position/particle_filter.h"
#include "apmap/position/scan_evaluation.h"

namespace apmap::position {

struct FusedPoint {
  double t_s = 0.0;
  double x_m = 0.0, y_m = 0.0;
  int floor = 0;
  bool has_floor = false;
  double r95_m = 0.0;
};

// The trajectory point of a filter estimate.
FusedPoint ToFusedPoint(const FilterEstimate& estimate);

// The filter must be started (StartKnown or StartUnknown) by the caller; a known start gives
// a first point at t_start_s. steps and scans each in time order.
std::vector<FusedPoint> FuseWalk(ParticleFilter& filter, const std::vector<PdrStep>& steps,
                                 const std::vector<Scan>& scans, double t_start_s);

struct WalkFusionEvaluation {
  std::vector<ScoredFix> points;  // fix: x, y, floor, r95 of the trajectory at the truth's time
  std::size_t before_first_point = 0;
};

WalkFusionEvaluation EvaluateFusedWalk(const std::vector<FusedPoint>& trajectory,
                                       const std::vector<TruthPoint>& truth);

}  // namespace apmap::position
