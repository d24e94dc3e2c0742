// Dead reckoning of recorded walks against their ground truth, one walk at a time and pooled
// over all truth points (thesis §8.2 and §8.4; `apmap eval-track`). Pure functions, no I/O.
//
// Each walk is replayed through the Navigator (replay.h) from the thesis' start convention
// (§8.2, StartPoseFromTruth): the first truth point, heading towards the next truth point that
// differs from it by more than 1 cm; (0, 0) and north when the truth has no such points. The
// replayed trajectory is then compared with the truth by EvaluateTrack
// (trajectory_evaluation.h). Pooled over the errors ε_j of every truth point of every walk:
//   median and p90 = Quantile(ε, 0.5 / 0.9) (core/statistics.h), max = max ε,
//   ATE = sqrt(mean ε²) (no alignment, as per walk), all 0 when there are no truth points;
// and the error model e(t, d) = c + k1·t + k2·d of §8.4 fitted to all of them.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "apmap/core/samples.h"
#include "apmap/nav/navigator.h"
#include "apmap/nav/trajectory_evaluation.h"

namespace apmap::nav {

// One recorded walk: the sensor streams of a phone log and its ground truth.
struct RecordedWalk {
  std::string name;                         // e.g. the log's path, for messages and reports
  std::vector<Vec3Sample> accel;            // m/s², body frame, time order
  std::vector<Vec3Sample> gyro;             // rad/s
  std::vector<Vec3Sample> mag;              // µT
  std::vector<WifiScan> wifi;               // scans (they do not change the trajectory)
  std::vector<TruthPoint> truth;            // local metres, time order
  std::vector<Vec3Sample> rotation_vector;  // Android rotation vector (sensor_log.h), may be empty
  std::string device;  // phone model, for per-device calibration (step_length_calibration.h)
};

struct WalkEvaluation {
  TrackEvaluation evaluation;             // against the walk's truth
  std::vector<TimedPosition> trajectory;  // the replayed trajectory (start point, then steps)
};

// Replays one walk with settings, start pose from its truth (see above).
WalkEvaluation EvaluateWalk(const RecordedWalk& walk, NavigatorSettings settings);

// Replays every walk (same order) with settings, start pose from its truth (see above).
// settings.tracker's start position and heading are replaced per walk.
std::vector<WalkEvaluation> EvaluateWalks(const std::vector<RecordedWalk>& walks,
                                          const NavigatorSettings& settings);

struct PooledTrackError {
  std::size_t points = 0;  // truth points of all walks
  double median_m = 0.0;   // NaN when points = 0 (Quantile of nothing)
  double p90_m = 0.0;      // NaN when points = 0
  double max_m = 0.0;      // 0 when points = 0
  double ate_m = 0.0;      // 0 when points = 0
};

PooledTrackError PoolTrackErrors(const std::vector<WalkEvaluation>& walks);

// ε of every truth point of every walk, walk by walk.
std::vector<double> PooledErrors(const std::vector<WalkEvaluation>& walks);

// FitErrorModel over the error samples of all walks.
ErrorModelFit FitErrorModelOverWalks(const std::vector<WalkEvaluation>& walks);

}  // namespace apmap::nav
