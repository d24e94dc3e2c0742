// Attitude and heading reference system (AHRS): the phone's attitude q_world_body (world = ENU
// with y towards magnetic north, docs/navigation.md) from gyroscope, accelerometer and
// magnetometer, with the rejection of accelerations and magnetic disturbances that the thesis
// lacked (§11.2: "the magnetometer failed indoors").
//
// Filter (complementary, Mahony-style; the design ideas — a proportional pull of the integrated
// gyroscope toward gravity and magnetic north, a gain that starts high and ramps down, and
// rejection of a sensor whose error is implausible with a recovery after a while — follow
// R. Mahony et al., "Nonlinear complementary filters on the special orthogonal group", IEEE TAC
// 2008, S. Madgwick's thesis (Univ. of Bristol, 2014, ch. 7) and the README of x-io's Fusion
// AHRS; this is an independent implementation):
//   q ← q ⊙ q(dt·(ω̄ + K(t)·(e_a + e_m)))                      (trapezoid ω̄, core/quaternion.h)
//   e_a = â × û,   â = a/|a|, û = q⁻¹ ⊙ ẑ  (the estimated up in body coordinates)
//   e_m = ψ_m · û, ψ_m = atan2(h_x, h_y),  h = (q ⊙ m)_xy   (the horizontal field in the world)
// e_a turns only roll and pitch (it is perpendicular to û); e_m turns only yaw, by the angle
// between the measured horizontal field and north, so a disturbed magnetometer can never tilt
// the attitude. K(t) ramps linearly from startup_gain to gain over startup_s (the first
// accelerometer and magnetometer samples also initialise q directly, initial_attitude.h).
//
// Rejection (after the start-up; a rejected sample's error is 0):
//   accelerometer: ||a| − g₀| > accel_tolerance_mps2, or angle(â, û) > accel_rejection_rad —
//     the phone accelerates (a step's swing); the gyroscope bridges it.
//   magnetometer: ||m| − |m|_ref| > mag_tolerance_ut, or |δ − δ_ref| > dip_tolerance_rad
//     (δ = the dip angle of m below the horizontal), or |ψ_m| > mag_rejection_rad. The reference
//     |m|_ref, δ_ref is learnt over the start-up and then follows accepted samples with the time
//     constant reference_time_constant_s ("the recent well-behaved field"): steel and currents
//     indoors change the magnitude and the dip of the field far more often than they keep both
//     and only turn its direction. Only the ψ_m test recovers: rejected for longer than
//     recovery_s without a magnitude/dip fault means the estimate has drifted, not the field,
//     so the next samples are accepted (flag mag_recovering).
//   the accelerometer recovers likewise after recovery_s of continuous angle rejections.
//
// Streaming: per-sample updates never throw, never fail and allocate nothing; non-finite or
// out-of-order samples are dropped and counted. Settings are validated at construction.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "apmap/core/quaternion.h"

namespace apmap::nav {

struct AhrsSettings {
  // Proportional gain after the start-up, 1/s, in [0, 10]. 0.5 (Fusion's default): a 2 s time
  // constant, long against a step's accelerations (0.5 s, and rejected anyway), short against
  // gyroscope drift (degrees per minute on phone MEMS parts).
  double gain_per_s = 0.5;
  // Gain at the first sample, ramped linearly down to gain_per_s over startup_s, 1/s, in
  // [gain_per_s, 100]. 10 converges from any start in well under a second; rejection is off
  // during the start-up.
  double startup_gain_per_s = 10.0;
  double startup_s = 3.0;  // s, in [0, 60]
  // Accelerometer rejection, m/s² in (0, 20] and rad in (0, π]. 2 m/s² (0.2 g) keeps the quiet
  // parts of a step cycle and drops the heel strikes; 15° is the largest tilt error we trust.
  double accel_tolerance_mps2 = 2.0;
  double accel_rejection_rad = 15.0 * 3.14159265358979323846 / 180.0;
  // Magnetometer rejection, µT in (0, 100], rad in (0, π/2], rad in (0, π]. The geomagnetic
  // field is 22–67 µT; 8 µT and 8° are about what an office desk or a steel door frame adds at
  // 0.5 m. 45°: a larger heading jump in one sample is a disturbance or a drifted estimate.
  double mag_tolerance_ut = 8.0;
  double dip_tolerance_rad = 8.0 * 3.14159265358979323846 / 180.0;
  double mag_rejection_rad = 45.0 * 3.14159265358979323846 / 180.0;
  // Time constant of the reference field after the start-up, s, in [1, 1e6].
  double reference_time_constant_s = 60.0;
  // A sensor rejected by its direction test for this long is accepted again, s, in (0, 600].
  double recovery_s = 10.0;
  bool use_magnetometer = true;  // false: a 6-axis AHRS (yaw from the gyroscope only)
  // Gyroscope gaps longer than this are not integrated (counted), s, > 0.
  double max_gyro_gap_s = 1.0;

  void Validate() const;  // throws std::invalid_argument naming the field
};

// What the filter did with the sensors so far (for status and tests).
struct AhrsFlags {
  bool initialised = false;     // a first accelerometer sample has set the attitude
  bool startup = true;          // within startup_s of the first accelerometer sample
  bool accel_rejected = false;  // the latest accelerometer sample was rejected
  bool mag_rejected = false;    // the latest magnetometer sample was rejected
  bool mag_recovering = false;  // the latest accepted magnetometer sample came from recovery
  std::int64_t accel_rejections = 0;
  std::int64_t mag_rejections = 0;
  std::int64_t dropped_samples = 0;
  std::int64_t gyro_gaps = 0;
};

class Ahrs {
 public:
  explicit Ahrs(const AhrsSettings& settings = {});

  void UpdateGyroscope(double t_s, const Eigen::Vector3d& omega_body_radps);
  void UpdateAccelerometer(double t_s, const Eigen::Vector3d& accel_body_mps2);
  void UpdateMagnetometer(double t_s, const Eigen::Vector3d& mag_body_ut);
  void SetGyroBias(const Eigen::Vector3d& bias_radps) { bias_ = bias_radps; }

  const Quaternion& q_world_body() const { return q_world_body_; }
  // Heading of the body y axis (the top edge of the phone) in the world's horizontal plane,
  // counter-clockwise from magnetic north, rad in (−π, π] (docs/navigation.md's α convention).
  double YawOfBodyYRad() const;
  const AhrsFlags& flags() const { return flags_; }
  double reference_field_ut() const { return ref_field_ut_; }
  double reference_dip_rad() const { return ref_dip_rad_; }

  void Reset();

 private:
  double GainPerS(double t_s) const;
  bool InStartup(double t_s) const;

  AhrsSettings settings_;
  Quaternion q_world_body_ = Quaternion::Identity();
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_error_ = Eigen::Vector3d::Zero();  // e_a, body
  Eigen::Vector3d mag_error_ = Eigen::Vector3d::Zero();    // e_m, body
  Eigen::Vector3d last_mag_ = Eigen::Vector3d::Zero();     // for the first accel sample
  bool have_mag_ = false;
  bool heading_set_ = false;  // yaw initialised from the magnetometer
  AhrsFlags flags_;
  double t_first_s_ = 0.0;
  double t_last_accel_s_ = 0.0;
  double t_last_mag_s_ = 0.0;
  bool have_gyro_ = false;
  double t_last_gyro_s_ = 0.0;
  Eigen::Vector3d last_omega_ = Eigen::Vector3d::Zero();
  double ref_field_ut_ = 0.0;
  double ref_dip_rad_ = 0.0;
  double ref_weight_ = 0.0;                     // start-up: number of samples in the running mean
  double accel_angle_rejected_since_s_ = -1.0;  // < 0: not being rejected
  double mag_angle_rejected_since_s_ = -1.0;
};

}  // namespace apmap::nav
