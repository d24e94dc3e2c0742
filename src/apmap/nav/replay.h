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

#include <algorithm>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/core/samples.h"
#include "apmap/nav/navigator.h"
#include "apmap/nav/trajectory_evaluation.h"

namespace apmap::nav {

// Recorded sensor streams, each in time order (views: the vectors must outlive their use).
struct RecordedStreams {
  std::span<const Vec3Sample> accel, gyro, mag, rotation_vector;
  std::span<const WifiScan> wifi;

  // The earliest sample of any stream (where a replay starts); +inf when every stream is empty.
  double FirstTimeS() const {
    double t = std::numeric_limits<double>::infinity();
    for (const auto* s : {&accel, &gyro, &mag, &rotation_vector}) {
      if (!s->empty()) t = std::min(t, s->front().t_s);
    }
    if (!wifi.empty()) t = std::min(t, wifi.front().t_s);
    return t;
  }
};

// Every sample of streams, in the replay order above, to sink: sink.OnRotationVector(sample),
// sink.OnGyroscope(sample), sink.OnAccelerometer(index, sample), sink.OnMagnetometer(sample),
// sink.OnWifiScan(scan). The one merge behind ReplayNavigator and fusion/recorded_walk_fusion.h.
template <class Sink>
void ReplayInTimeOrder(const RecordedStreams& streams, Sink& sink) {
  const auto& accel = streams.accel;
  const auto& gyro = streams.gyro;
  const auto& mag = streams.mag;
  const auto& rv = streams.rotation_vector;
  const auto& wifi = streams.wifi;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::size_t ia = 0, ig = 0, im = 0, iw = 0, ir = 0;
  while (ia < accel.size() || ig < gyro.size() || im < mag.size() || iw < wifi.size() ||
         ir < rv.size()) {
    const double ta = ia < accel.size() ? accel[ia].t_s : kInf;
    const double tg = ig < gyro.size() ? gyro[ig].t_s : kInf;
    const double tm = im < mag.size() ? mag[im].t_s : kInf;
    const double tw = iw < wifi.size() ? wifi[iw].t_s : kInf;
    // The rotation vector first at a tie, like the gyroscope: the heading of the instant.
    if (ir < rv.size() && rv[ir].t_s <= ta && rv[ir].t_s <= tg && rv[ir].t_s <= tm &&
        rv[ir].t_s <= tw) {
      sink.OnRotationVector(rv[ir++]);
    } else if (tg <= ta && tg <= tm && tg <= tw) {
      sink.OnGyroscope(gyro[ig++]);
    } else if (ta <= tm && ta <= tw) {
      sink.OnAccelerometer(ia, accel[ia]);
      ++ia;
    } else if (tm <= tw) {
      sink.OnMagnetometer(mag[im++]);
    } else {
      sink.OnWifiScan(wifi[iw++]);
    }
  }
}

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
