// Offline replay of recorded sensor streams through the streaming Navigator, for evaluation
// (tests, `apmap eval-track`): the accelerometer, gyroscope and magnetometer samples are
// merged in time order (ties: gyroscope, then accelerometer, then magnetometer, then WiFi
// scans, so a step is placed with the heading of the same instant and a scan sees the steps
// of its instant; a rotation-vector sample goes before everything of its instant) and pushed one by
// one, exactly as a phone would deliver them. Every WiFi scan becomes measurements (thesis §10.1.1)
// at the position current when it completed. Also the thesis' start convention for logs with ground
// truth (§8.2): the start position is the first truth point and the start heading points from the
// first to the second truth point.
#pragma once

#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/core/samples.h"
#include "apmap/nav/navigator.h"
#include "apmap/nav/trajectory_evaluation.h"

namespace apmap::nav {

struct ReplayResult {
  // The start point (at the first sample time) and the position after every step.
  std::vector<TimedPosition> trajectory;
  std::vector<TrajectoryPoint> steps;
  // For steps[k]: the index in accel of the sample whose arrival completed the step.
  std::vector<std::size_t> step_accel_index;
  std::vector<Measurement> measurements;  // one per (scan, AP), times as in the scans
  TrackerStatus status;
};

ReplayResult ReplayNavigator(const NavigatorSettings& settings,
                             const std::vector<Vec3Sample>& accel,
                             const std::vector<Vec3Sample>& gyro,
                             const std::vector<Vec3Sample>& mag,
                             const std::vector<WifiScan>& wifi = {},
                             const std::vector<Vec3Sample>& rotation_vector = {});

struct StartPose {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;  // counter-clockwise from north, atan2(−Δx, Δy)
  bool usable = false;       // false with fewer than two distinct truth points
};

// From the first two truth points (the second one that differs from the first by > 1 cm).
StartPose StartPoseFromTruth(const std::vector<TruthPoint>& truth);

}  // namespace apmap::nav
