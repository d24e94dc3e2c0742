// The phone-side navigation state without the step detector: gyroscope bias (gyro_bias.h),
// orientation and heading (orientation_tracker.h), step length (step_length.h), dead
// reckoning (dead_reckoning.h) and the error estimate (error_model.h), driven by sensor
// samples and by explicit step events (thesis §8.1). Navigator (navigator.h) adds the step
// detector in front of it; tests drive it with known step events.
//
// Every WiFi scan becomes one Measurement per access point heard (thesis §10.1.1), placed at
// the latest dead-reckoned position when the scan completed, with e = e(t − t0, |p − p0|).
//
// Time: t0 is the time of the first sample of any kind. Each sensor stream must be in time
// order on its own; a sample older than the previous one of the same stream is dropped and
// counted. The streams are independent, so a small skew between sensors (e.g. the gyroscope
// 20 ms behind the accelerometer) only changes which heading is "latest" at a step by that
// skew; nothing is reordered or buffered.
//
// Per-sample calls never throw and allocate nothing. Settings are validated at construction.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/core/samples.h"
#include "apmap/nav/dead_reckoning.h"
#include "apmap/nav/error_model.h"
#include "apmap/nav/gyro_bias.h"
#include "apmap/nav/orientation_tracker.h"
#include "apmap/nav/step_detector.h"
#include "apmap/nav/step_length.h"

namespace apmap::nav {

// Which heading a step event is placed with (thesis §8.1 uses the latest heading update).
enum class StepHeading {
  kLatest,    // thesis: the heading when the step event arrives
  kStepMean,  // the mean heading over the step: from the previous step event to this one
};

struct TrackerSettings {
  Eigen::Vector2d start_position_m = Eigen::Vector2d::Zero();  // p(0), local frame, m
  double start_heading_rad = 0.0;  // α0, counter-clockwise from local north, finite
  GyroBiasSettings gyro_bias;
  OrientationSettings orientation;
  StepLengthSettings step_length;
  ErrorModel error_model;
  // kStepMean: the displacement of a step is the integral of the walking direction over the
  // step, so its direction is the mean heading over the step, not the heading at the moment
  // the detector (which lags the foot strike by its filter delay) reports it.
  StepHeading step_heading = StepHeading::kStepMean;
  // kStepMean: the averaging window never reaches further back than this, s, in (0, 10].
  double max_step_duration_s = 1.5;
  // WiFi observations carry their age (WifiObservation::age_s: Android reports cached results
  // of earlier scans; over half the MS ILC rows repeat an older sighting). With this on, an
  // observation is placed where the phone was when the AP was last seen, t_scan − age, and a
  // repeat of an already reported sighting (same BSSID, same sighting time) is skipped, so a
  // cached RSSI is neither moved along the walk nor counted twice. Off (thesis §10.1.1):
  // every observation at the position when the scan completed.
  bool place_at_sighting_time = true;
  // Observations older than this are dropped (counted), s, in (0, 600]. 30 s covers the
  // 5–30 s cache ages seen in MS ILC logs; the step history reaches back kPositionHistory steps.
  double max_observation_age_s = 30.0;

  // The thesis design (§8.1–8.2): bias from the still period at the start (auto-detected
  // here, so a walk that starts at once keeps bias 0), quaternion yaw without tilt
  // correction, constant 0.9 m steps, the thesis error model.
  static TrackerSettings Thesis();
  void Validate() const;  // throws std::invalid_argument naming the field
};

// One dead-reckoned step: the position after it (thesis p(i)).
struct TrajectoryPoint {
  double t_s = 0.0;  // time of the step event
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;     // α_i used for the step
  double step_length_m = 0.0;   // l_s used for the step
  double error_m = 0.0;         // e(t, d) after the step
  std::int64_t step_index = 0;  // 1 for the first step
};

// What the tracker found out about its input (for the caller's summary).
struct TrackerStatus {
  bool gyro_bias_found = false;  // a still period was found at the start
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  double still_duration_s = 0.0;
  AttitudeSource attitude_source = AttitudeSource::kNone;
  std::int64_t steps = 0;
  // Non-finite, out of range (sensor_limits.h) or out-of-order samples, all streams; of
  // them, time_jumps: samples or scans more than kMaxTimeJumpS after the latest time.
  std::int64_t dropped_samples = 0;
  std::int64_t time_jumps = 0;
  std::int64_t gyro_gaps = 0;
  double path_length_m = 0.0;
  std::int64_t stale_observations = 0;     // WiFi observations older than the limit, dropped
  std::int64_t repeated_observations = 0;  // cached repeats of a reported sighting, skipped
};

class PedestrianTracker {
 public:
  explicit PedestrianTracker(const TrackerSettings& settings = {});

  // Each returns false when the sample is dropped: non-finite, outside the physical range of
  // its sensor, or a clock jump (sensor_limits.h); it is then counted and has no effect.
  bool PushAccelerometer(double t_s, const Eigen::Vector3d& accel_body_mps2);
  bool PushGyroscope(double t_s, const Eigen::Vector3d& omega_body_radps);
  bool PushMagnetometer(double t_s, const Eigen::Vector3d& mag_body_ut);
  // Android rotation vector values[0..2] (sensor_log.h); used by HeadingSource::kRotationVector.
  bool PushRotationVector(double t_s, const Eigen::Vector3d& rotation_vector);
  // A step event (from a StepDetector or a test). Returns the trajectory point it made.
  const TrajectoryPoint& PushStep(const StepEvent& step);
  // Appends one Measurement per accepted observation to *out (nullptr: only counts) and
  // returns their number: all of them in the thesis mode, else each at its sighting time
  // (see place_at_sighting_time; stale and repeated ones counted in status()). Allocation
  // happens only in *out and, once per new BSSID, in the sighting table.
  int PushWifiScan(const WifiScan& scan, std::vector<Measurement>* out);

  // Called after every step, with the new trajectory point (optional; no allocation).
  void SetStepCallback(std::function<void(const TrajectoryPoint&)> callback) {
    step_callback_ = std::move(callback);
  }

  const Eigen::Vector2d& position_m() const { return dead_reckoning_.position_m(); }
  double heading_rad() const { return orientation_.heading_rad(); }
  // e(t − t0, |p − p0|) at time t_s (the latest sample time when t_s is omitted).
  double ErrorM(double t_s) const;
  double ErrorM() const { return ErrorM(t_latest_s_); }
  double t_start_s() const { return t_start_s_; }
  double t_latest_s() const { return t_latest_s_; }
  const TrajectoryPoint& last_point() const { return last_point_; }
  TrackerStatus status() const;
  const OrientationTracker& orientation() const { return orientation_; }
  const TrackerSettings& settings() const { return settings_; }

  void Reset();

 private:
  void NoteTime(double t_s);
  // False (and counted) for a non-finite time, a value outside ±limit, or a clock jump.
  bool Admit(double t_s, const Eigen::Vector3d& value, double limit);
  bool IsTimeJump(double t_s) const;
  void RecordHeading(double t_s);
  double StepHeadingRad(double t_step_s) const;
  void AfterBiasSample();

  TrackerSettings settings_;
  GyroBiasEstimator bias_;
  OrientationTracker orientation_;
  StepLengthModel step_length_;
  DeadReckoning dead_reckoning_;
  std::function<void(const TrajectoryPoint&)> step_callback_;
  TrajectoryPoint last_point_;
  bool started_ = false;
  double t_start_s_ = 0.0;
  double t_latest_s_ = 0.0;
  double still_end_seen_s_ = 0.0;
  std::int64_t dropped_ = 0;
  std::int64_t time_jumps_ = 0;
  // Heading history for kStepMean: unwrapped heading after every gyroscope sample, a ring of
  // kHistory entries (5 s at 400 Hz), allocated once.
  static constexpr std::size_t kHistory = 2048;
  std::vector<double> history_t_s_;
  std::vector<double> history_heading_rad_;
  // Position after each of the last kPositionHistory steps (time, position), allocated once,
  // for placing a WiFi sighting where the phone was at its time.
  static constexpr std::size_t kPositionHistory = 1024;
  std::vector<TrajectoryPoint> step_history_;
  std::size_t step_history_next_ = 0;
  std::size_t step_history_size_ = 0;
  // Latest reported sighting time per BSSID (grows with the APs heard, in PushWifiScan only).
  std::unordered_map<std::string, double> last_sighting_s_;
  std::int64_t stale_observations_ = 0;
  std::int64_t repeated_observations_ = 0;
  // The position (and e) of the phone at time t_s, from the step history.
  bool PositionAt(double t_s, Eigen::Vector2d& position_m, double& error_m) const;
  std::size_t history_next_ = 0;
  std::size_t history_size_ = 0;
  double unwrapped_heading_rad_ = 0.0;
  double last_step_t_s_ = 0.0;
  bool have_step_ = false;
};

}  // namespace apmap::nav
