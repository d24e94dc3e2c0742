// Orientation of the phone and heading of the person (thesis §7.1, §8.1).
//
// Gyroscope tracking (§7.1.2): from the first gyroscope sample on, the rotation of the body
// relative to its first orientation b0 is integrated with the trapezoid rule,
//   Δq_k = q(r_k),  r_k = (t_k − t_{k−1})·(ω_k + ω_{k−1})/2 − b·dt,  q_b0_body ← q_b0_body ⊙ Δq_k,
// where b is the gyroscope bias (gyro_bias.h). The initial attitude q_world_b0 (§7.1.1,
// initial_attitude.h) is built from the accelerometer and magnetometer samples of the first
// `attitude_window_s`, each rotated into b0 with the current q_b0_body so a phone that is
// already moving still averages to gravity; q_world_body = q_world_b0 ⊙ q_b0_body.
//
// Heading of the person (§7.1.3, §8.1): α is measured counter-clockwise from the y axis
// (north) of the local frame. The phone–person offset q_p2p is fixed at t0 so that the person
// faces the given start heading α0 (§8.2): with the world-frame rotation since the start
// R(t) = q_world_b0 ⊙ q_b0_body(t) ⊙ q_world_b0⁻¹,
//   kQuaternionYaw (thesis):  α(t) = α0 + yaw(R(t)),   yaw as atan2(h_y, h_x) of h = R ⊙ x̂;
//   kVerticalRate:            α(t) = α0 + Σ dt·(ω̄_k · ẑ_body),  ẑ_body = q_world_body⁻¹ ⊙ ẑ,
// i.e. only the rotation about the current estimate of the vertical turns the person; the
// tilt of the phone never leaks into the heading. Both give α(t0) = α0 exactly.
//
// Tilt correction (beyond the thesis, off in Thesis()): §8.3.2 notes that drift about the
// world x/y axes corrupts the heading. With gain K > 0 the gyroscope rate is corrected
// Mahony-style toward the measured gravity direction, ω ← ω + K·(a/g₀ × ẑ_body), using the
// latest accelerometer sample a (g₀ = standard gravity; over a step cycle a averages to
// gravity, and a small K averages over many cycles: time constant ≈ 1/K). The correction is
// perpendicular to the vertical, so it never rotates the heading directly. No magnetometer.
//
// Heading source (beyond the thesis; §7.2 magnetometer aiding, §11.2):
//   kGyro (default): the gyroscope headings above; the magnetometer only sets the initial yaw.
//   kAhrs: the attitude of the AHRS (ahrs.h: gyroscope + accelerometer + magnetometer with
//     disturbance rejection), whose yaw is tied to magnetic north and so does not drift.
//   kRotationVector: Android's TYPE_ROTATION_VECTOR (the phone's own fusion, also magnetic
//     north), pushed with UpdateRotationVector.
// With an absolute attitude q_abs and ψ(t) the azimuth (counter-clockwise from north) of a
// body-fixed forward axis f_body rotated into the world:
//   relative (default): α(t) = ψ(t) + (α_gyro(t_ref) − ψ(t_ref)), t_ref = the end of the
//     AHRS start-up (its yaw has converged) or the first rotation-vector sample; before t_ref
//     α is the gyroscope heading. The start heading α0 still fixes the offset, so the
//     magnetometer only removes the drift. f_body is the more horizontal of body y and z at
//     t_ref (phone flat in the hand: y; upright in a pocket: z), projected on the horizontal.
//   absolute: α(t) = ψ_y(t) − θ, ψ_y the azimuth of the body y axis (the phone held in front,
//     its top edge pointing where the person walks) and θ = local_rotation_rad, the rotation of
//     the local frame from the world (docs/navigation.md: q_world_local = Rz(θ)). α0 is not used.
//   absolute start: the gyroscope heading with its start replaced by the absolute one,
//     α(t) = α_gyro(t) + c, c = circular mean of (ψ_y − θ − α_gyro) over the samples of
//     [t_ref, t_ref + absolute_start_window_s] (the running mean until the window is full, then
//     frozen): magnetic north only fixes the start heading, averaged so that one disturbed spot
//     cannot set it, and the gyroscope carries it (short walks in a disturbed field).
//
// Per-sample updates never throw and allocate nothing; bad samples (non-finite, time going
// backwards or not advancing) are dropped and counted.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "apmap/core/quaternion.h"
#include "apmap/nav/ahrs.h"
#include "apmap/nav/initial_attitude.h"

namespace apmap::nav {

enum class HeadingMode {
  kQuaternionYaw,  // thesis §7.1.3: yaw of the tracked orientation
  kVerticalRate,   // integrate the gyroscope component along the estimated vertical
};

enum class HeadingSource {
  kGyro,            // integrated gyroscope (heading_mode), the default
  kAhrs,            // the AHRS of ahrs.h
  kRotationVector,  // Android's rotation vector (UpdateRotationVector)
};

enum class HeadingReference {
  kRelative,       // offset from the start heading α0 (the default)
  kAbsolute,       // absolute yaw minus local_rotation_rad throughout
  kAbsoluteStart,  // absolute yaw minus local_rotation_rad at t_ref, the gyroscope after
};

struct OrientationSettings {
  HeadingMode heading_mode = HeadingMode::kVerticalRate;
  HeadingSource heading_source = HeadingSource::kGyro;
  AhrsSettings ahrs;  // kAhrs
  // kAhrs / kRotationVector: how the absolute yaw becomes the heading (see above).
  HeadingReference heading_reference = HeadingReference::kRelative;
  // θ of q_world_local = Rz(θ), rad, finite: the counter-clockwise angle from magnetic north
  // (world +y) to local north (+y of the map). Only with kAbsolute / kAbsoluteStart.
  double local_rotation_rad = 0.0;
  // kAbsoluteStart: averaging window, s, in [0, 600]. 10 s ≈ 13 m of walking: long against the
  // metre-scale patches of a disturbed indoor field, short against the gyroscope's drift.
  double absolute_start_window_s = 10.0;
  // Mahony tilt-correction gain K, rad/s per unit error (1/s), in [0, 10]; 0 = pure gyroscope
  // (thesis). 0.05 gives a ~20 s time constant: long against a step (0.5 s) and a turn
  // (1–3 s), so walking accelerations average out, short against the minutes-long drift.
  double tilt_correction_gain_per_s = 0.05;
  // Window from the first accelerometer sample over which gravity (and the magnetic field)
  // are averaged for the initial attitude (§7.1.1), s, in (0, 60]. 2 s covers ~4 steps, so a
  // walk that starts at once still averages its step accelerations out.
  double attitude_window_s = 2.0;
  // Use the magnetometer for the initial yaw (§7.1.1). The heading of the person does not
  // depend on it (the start heading is given), only q_world_body does.
  bool use_magnetometer = true;
  // Gyroscope gaps longer than this are not integrated (counted in gyro_gaps()), s, > 0.
  double max_gyro_gap_s = 1.0;

  static OrientationSettings Thesis();
  void Validate() const;  // throws std::invalid_argument
};

class OrientationTracker {
 public:
  // start_heading_rad: α0, counter-clockwise from local north, any finite value.
  explicit OrientationTracker(const OrientationSettings& settings = {},
                              double start_heading_rad = 0.0);

  void UpdateGyroscope(double t_s, const Eigen::Vector3d& omega_body_radps);
  void UpdateAccelerometer(double t_s, const Eigen::Vector3d& accel_body_mps2);
  // During the attitude window: averaged into the initial attitude; kAhrs: also the AHRS.
  void UpdateMagnetometer(double t_s, const Eigen::Vector3d& mag_body_ut);
  // Android rotation vector values[0..2] (axis·sin(θ/2), body → world ENU; w = sqrt(1 − |v|²)).
  // Used with kRotationVector only; |v| > 1 + 1e-3 or non-finite samples are dropped.
  void UpdateRotationVector(double t_s, const Eigen::Vector3d& rotation_vector);

  // Bias subtracted from every following gyroscope sample (rad/s, body).
  void SetGyroBias(const Eigen::Vector3d& bias_radps) {
    bias_ = bias_radps;
    ahrs_.SetGyroBias(bias_radps);
  }
  // Declares the phone still since the start: the body rotation integrated so far (bias
  // only) is discarded, q_b0_body = identity, heading = α0.
  void ResetRelativeRotation();

  double heading_rad() const;  // α, (−π, π]
  Quaternion q_world_body() const { return (q_world_b0_ * q_b0_body_).normalized(); }
  const Quaternion& q_b0_body() const { return q_b0_body_; }
  AttitudeSource attitude_source() const { return attitude_.source; }
  bool attitude_final() const { return attitude_final_; }
  std::int64_t dropped_samples() const { return dropped_; }
  std::int64_t gyro_gaps() const { return gaps_; }
  const Ahrs& ahrs() const { return ahrs_; }
  // False until the absolute source is in use (kGyro: always false).
  bool absolute_source_active() const;

  void Reset(double start_heading_rad);

 private:
  void RefreshAttitude();
  double GyroHeadingRad() const;
  // The absolute attitude of the selected source; false when there is none (yet).
  bool AbsoluteAttitude(Quaternion& q_world_body) const;
  void UpdateReference(double t_s);

  OrientationSettings settings_;
  double start_heading_rad_ = 0.0;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  Quaternion q_b0_body_ = Quaternion::Identity();
  Quaternion q_world_b0_ = Quaternion::Identity();
  InitialAttitude attitude_;
  bool attitude_final_ = false;
  bool have_accel_ = false;
  double t_first_accel_s_ = 0.0;
  double t_last_accel_s_ = 0.0;
  Eigen::Vector3d gravity_sum_b0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d mag_sum_b0_ = Eigen::Vector3d::Zero();
  std::int64_t mag_n_ = 0;
  double t_last_mag_s_ = 0.0;
  Eigen::Vector3d tilt_error_body_ = Eigen::Vector3d::Zero();
  bool have_gyro_ = false;
  double t_last_gyro_s_ = 0.0;
  Eigen::Vector3d last_omega_ = Eigen::Vector3d::Zero();
  double vertical_heading_rad_ = 0.0;  // Σ dt·(ω̄·ẑ_body), kVerticalRate
  std::int64_t dropped_ = 0;
  std::int64_t gaps_ = 0;
  Ahrs ahrs_;
  Quaternion q_rv_world_body_ = Quaternion::Identity();
  bool have_rv_ = false;
  double t_last_rv_s_ = 0.0;
  bool have_reference_ = false;
  Eigen::Vector3d forward_body_ = Eigen::Vector3d::UnitY();  // f_body
  double heading_offset_rad_ = 0.0;                          // α − ψ after t_ref
  double start_correction_rad_ = 0.0;                        // kAbsoluteStart: c
  double t_reference_s_ = 0.0;
  double correction_sin_sum_ = 0.0;
  double correction_cos_sum_ = 0.0;
  bool correction_frozen_ = false;
};

}  // namespace apmap::nav
