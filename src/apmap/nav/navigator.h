// The streaming phone-side navigator (thesis §8.1, §10.1.1): step detection (step_detector.h,
// §6) in front of the PedestrianTracker (bias, orientation, step length, dead reckoning,
// error estimate). Push accelerometer, gyroscope and magnetometer samples and WiFi scans as
// they arrive; read position, heading and error at any time; every WiFi scan becomes one
// Measurement per access point at the latest position when the scan completed.
//
// Ordering policy (as PedestrianTracker): each sensor stream must be in time order on its
// own (an older sample of the same stream is dropped and counted); streams may interleave in
// any way, and a small skew between them only shifts which heading is "latest" when a step
// event is emitted. Step events leave the detector with its filter delay (~0.1–0.3 s with
// the 2 Hz Butterworth of §6.2); each is placed with the heading current at that moment
// (the thesis' "latest heading update", §8.1).
//
// Steps and trajectory points: PushAccelerometer returns the number of new steps, readable
// with NewPoint(k) until the next PushAccelerometer, or through SetStepCallback. No
// allocation per sensor sample.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/core/samples.h"
#include "apmap/nav/pedestrian_tracker.h"
#include "apmap/nav/step_detector.h"

namespace apmap::nav {

struct NavigatorSettings {
  TrackerSettings tracker;
  StepDetectorSettings step_detector;

  // Thesis design throughout: TrackerSettings::Thesis() and StepDetectorSettings::Thesis().
  static NavigatorSettings Thesis();
  void Validate() const;  // throws std::invalid_argument
};

class Navigator {
 public:
  // At most this many steps are reported per accelerometer sample (a 20 Hz step detector
  // emits at most one step per grid sample; several only after a gap).
  static constexpr int kMaxNewSteps = 8;

  explicit Navigator(const NavigatorSettings& settings = {});

  // Returns the number of steps completed by this sample (≤ kMaxNewSteps reported).
  int PushAccelerometer(double t_s, const Eigen::Vector3d& accel_body_mps2);
  void PushGyroscope(double t_s, const Eigen::Vector3d& omega_body_radps);
  void PushMagnetometer(double t_s, const Eigen::Vector3d& mag_body_ut);
  void PushRotationVector(double t_s, const Eigen::Vector3d& rotation_vector) {
    tracker_.PushRotationVector(t_s, rotation_vector);
  }
  int PushWifiScan(const WifiScan& scan, std::vector<Measurement>* out) {
    return tracker_.PushWifiScan(scan, out);
  }

  // k < value returned by the last PushAccelerometer.
  const TrajectoryPoint& NewPoint(int k) const { return new_points_[static_cast<std::size_t>(k)]; }
  void SetStepCallback(std::function<void(const TrajectoryPoint&)> callback) {
    tracker_.SetStepCallback(std::move(callback));
  }

  const Eigen::Vector2d& position_m() const { return tracker_.position_m(); }
  double heading_rad() const { return tracker_.heading_rad(); }
  double ErrorM() const { return tracker_.ErrorM(); }
  double ErrorM(double t_s) const { return tracker_.ErrorM(t_s); }
  std::int64_t step_count() const { return tracker_.status().steps; }
  TrackerStatus status() const { return tracker_.status(); }
  const PedestrianTracker& tracker() const { return tracker_; }
  const NavigatorSettings& settings() const { return settings_; }

  void Reset();

 private:
  NavigatorSettings settings_;
  StepDetector detector_;
  PedestrianTracker tracker_;
  std::array<TrajectoryPoint, kMaxNewSteps> new_points_{};
};

}  // namespace apmap::nav
