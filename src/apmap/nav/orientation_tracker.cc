#include "apmap/nav/orientation_tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "apmap/core/units.h"

namespace apmap::nav {

namespace {
void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("OrientationSettings: ") + what);
}
}  // namespace

OrientationSettings OrientationSettings::Thesis() {
  OrientationSettings s;
  s.heading_mode = HeadingMode::kQuaternionYaw;
  s.tilt_correction_gain_per_s = 0.0;
  s.attitude_window_s = 1.0;
  return s;
}

void OrientationSettings::Validate() const {
  Require(std::isfinite(tilt_correction_gain_per_s) && tilt_correction_gain_per_s >= 0.0 &&
              tilt_correction_gain_per_s <= 10.0,
          "tilt_correction_gain_per_s must be in [0, 10]");
  Require(std::isfinite(attitude_window_s) && attitude_window_s > 0.0 && attitude_window_s <= 60.0,
          "attitude_window_s must be in (0, 60]");
  Require(std::isfinite(max_gyro_gap_s) && max_gyro_gap_s > 0.0, "max_gyro_gap_s must be > 0");
  Require(heading_mode == HeadingMode::kQuaternionYaw || heading_mode == HeadingMode::kVerticalRate,
          "unknown heading_mode");
  Require(heading_source == HeadingSource::kGyro || heading_source == HeadingSource::kAhrs ||
              heading_source == HeadingSource::kRotationVector,
          "unknown heading_source");
  Require(std::isfinite(local_rotation_rad), "local_rotation_rad must be finite");
  Require(std::isfinite(absolute_start_window_s) && absolute_start_window_s >= 0.0 &&
              absolute_start_window_s <= 600.0,
          "absolute_start_window_s must be in [0, 600]");
  Require(heading_reference == HeadingReference::kRelative ||
              heading_reference == HeadingReference::kAbsolute ||
              heading_reference == HeadingReference::kAbsoluteStart,
          "unknown heading_reference");
  ahrs.Validate();
}

OrientationTracker::OrientationTracker(const OrientationSettings& settings,
                                       double start_heading_rad)
    : settings_(settings), ahrs_(settings.ahrs) {
  settings_.Validate();
  if (!std::isfinite(start_heading_rad)) {
    throw std::invalid_argument("OrientationTracker: start heading must be finite");
  }
  Reset(start_heading_rad);
}

void OrientationTracker::Reset(double start_heading_rad) {
  start_heading_rad_ = start_heading_rad;
  bias_.setZero();
  q_b0_body_ = Quaternion::Identity();
  q_world_b0_ = Quaternion::Identity();
  attitude_ = InitialAttitude{};
  attitude_final_ = false;
  have_accel_ = false;
  t_first_accel_s_ = t_last_accel_s_ = 0.0;
  gravity_sum_b0_.setZero();
  mag_sum_b0_.setZero();
  mag_n_ = 0;
  t_last_mag_s_ = 0.0;
  tilt_error_body_.setZero();
  have_gyro_ = false;
  t_last_gyro_s_ = 0.0;
  last_omega_.setZero();
  vertical_heading_rad_ = 0.0;
  dropped_ = 0;
  gaps_ = 0;
  ahrs_.Reset();
  q_rv_world_body_ = Quaternion::Identity();
  have_rv_ = false;
  t_last_rv_s_ = 0.0;
  have_reference_ = false;
  forward_body_ = Eigen::Vector3d::UnitY();
  heading_offset_rad_ = 0.0;
  start_correction_rad_ = 0.0;
  t_reference_s_ = 0.0;
  correction_sin_sum_ = correction_cos_sum_ = 0.0;
  correction_frozen_ = false;
}

void OrientationTracker::ResetRelativeRotation() {
  q_b0_body_ = Quaternion::Identity();
  vertical_heading_rad_ = 0.0;
}

void OrientationTracker::RefreshAttitude() {
  attitude_ = AttitudeFromGravityMagnetic(gravity_sum_b0_, mag_sum_b0_,
                                          settings_.use_magnetometer && mag_n_ > 0);
  q_world_b0_ = attitude_.q_world_body;
}

void OrientationTracker::UpdateGyroscope(double t_s, const Eigen::Vector3d& omega_body_radps) {
  if (!std::isfinite(t_s) || !omega_body_radps.allFinite() ||
      (have_gyro_ && t_s <= t_last_gyro_s_)) {
    ++dropped_;
    return;
  }
  if (settings_.heading_source == HeadingSource::kAhrs) {
    ahrs_.UpdateGyroscope(t_s, omega_body_radps);
    UpdateReference(t_s);
  }
  Eigen::Vector3d omega = omega_body_radps - bias_;
  if (attitude_final_ && settings_.tilt_correction_gain_per_s > 0.0) {
    omega += settings_.tilt_correction_gain_per_s * tilt_error_body_;
  }
  if (have_gyro_) {
    const double dt = t_s - t_last_gyro_s_;
    if (dt > settings_.max_gyro_gap_s) {
      ++gaps_;
    } else {
      const Eigen::Vector3d omega_mean = 0.5 * (omega + last_omega_);
      if (settings_.heading_mode == HeadingMode::kVerticalRate) {
        const Eigen::Vector3d up_body = q_world_body().conjugate() * Eigen::Vector3d::UnitZ();
        vertical_heading_rad_ += dt * omega_mean.dot(up_body);
      }
      q_b0_body_ = IntegrateGyroTrapezoid(q_b0_body_, last_omega_, omega, dt);
    }
  }
  have_gyro_ = true;
  t_last_gyro_s_ = t_s;
  last_omega_ = omega;
}

void OrientationTracker::UpdateAccelerometer(double t_s, const Eigen::Vector3d& accel_body_mps2) {
  if (!std::isfinite(t_s) || !accel_body_mps2.allFinite() ||
      (have_accel_ && t_s < t_last_accel_s_)) {
    ++dropped_;
    return;
  }
  if (settings_.heading_source == HeadingSource::kAhrs) {
    ahrs_.UpdateAccelerometer(t_s, accel_body_mps2);
    UpdateReference(t_s);
  }
  if (!have_accel_) {
    have_accel_ = true;
    t_first_accel_s_ = t_s;
  }
  t_last_accel_s_ = t_s;
  if (!attitude_final_) {
    if (t_s - t_first_accel_s_ <= settings_.attitude_window_s) {
      gravity_sum_b0_ += q_b0_body_ * accel_body_mps2;
      RefreshAttitude();
      return;
    }
    attitude_final_ = true;
  }
  // Mahony error: measured (a/g₀) × estimated up, both in body coordinates.
  const Eigen::Vector3d up_body = q_world_body().conjugate() * Eigen::Vector3d::UnitZ();
  tilt_error_body_ = (accel_body_mps2 / kStandardGravity).cross(up_body);
}

void OrientationTracker::UpdateMagnetometer(double t_s, const Eigen::Vector3d& mag_body_ut) {
  if (!std::isfinite(t_s) || !mag_body_ut.allFinite() || (mag_n_ > 0 && t_s < t_last_mag_s_)) {
    ++dropped_;
    return;
  }
  t_last_mag_s_ = t_s;
  if (settings_.heading_source == HeadingSource::kAhrs) {
    ahrs_.UpdateMagnetometer(t_s, mag_body_ut);
    UpdateReference(t_s);
  }
  if (attitude_final_ || !settings_.use_magnetometer) return;  // aiding: not in this version
  if (have_accel_ && t_s - t_first_accel_s_ > settings_.attitude_window_s) return;
  mag_sum_b0_ += q_b0_body_ * mag_body_ut;
  ++mag_n_;
  if (have_accel_) RefreshAttitude();
}

void OrientationTracker::UpdateRotationVector(double t_s, const Eigen::Vector3d& rotation_vector) {
  const double n2 = rotation_vector.squaredNorm();
  if (!std::isfinite(t_s) || !rotation_vector.allFinite() || n2 > (1.0 + 1e-3) * (1.0 + 1e-3) ||
      (have_rv_ && t_s < t_last_rv_s_)) {
    ++dropped_;
    return;
  }
  if (settings_.heading_source != HeadingSource::kRotationVector) return;
  const double w = std::sqrt(std::max(0.0, 1.0 - n2));
  q_rv_world_body_ =
      Quaternion(w, rotation_vector.x(), rotation_vector.y(), rotation_vector.z()).normalized();
  have_rv_ = true;
  t_last_rv_s_ = t_s;
  UpdateReference(t_s);
}

bool OrientationTracker::AbsoluteAttitude(Quaternion& q_world_body) const {
  switch (settings_.heading_source) {
    case HeadingSource::kAhrs:
      if (!ahrs_.flags().initialised) return false;
      q_world_body = ahrs_.q_world_body();
      return true;
    case HeadingSource::kRotationVector:
      if (!have_rv_) return false;
      q_world_body = q_rv_world_body_;
      return true;
    case HeadingSource::kGyro:
      break;
  }
  return false;
}

namespace {
// Azimuth of a world vector, counter-clockwise from north (+y), the α convention.
double AzimuthRad(const Eigen::Vector3d& v_world) { return std::atan2(-v_world.x(), v_world.y()); }
}  // namespace

void OrientationTracker::UpdateReference(double t_s) {
  if (settings_.heading_reference == HeadingReference::kAbsolute) return;
  if (have_reference_ &&
      (settings_.heading_reference == HeadingReference::kRelative || correction_frozen_)) {
    return;
  }
  Quaternion q;
  if (!AbsoluteAttitude(q)) return;
  if (settings_.heading_source == HeadingSource::kAhrs && ahrs_.flags().startup) return;
  if (settings_.heading_reference == HeadingReference::kAbsoluteStart) {
    if (!have_reference_) t_reference_s_ = t_s;
    have_reference_ = true;
    if (t_s - t_reference_s_ > settings_.absolute_start_window_s) {
      correction_frozen_ = true;
      return;
    }
    // The AHRS yaw of a rejected (disturbed) field is gyroscope-carried: not new evidence.
    if (settings_.heading_source == HeadingSource::kAhrs && ahrs_.flags().mag_rejected &&
        correction_cos_sum_ != 0.0) {
      return;
    }
    const double c =
        AzimuthRad(q * Eigen::Vector3d::UnitY()) - settings_.local_rotation_rad - GyroHeadingRad();
    correction_sin_sum_ += std::sin(c);
    correction_cos_sum_ += std::cos(c);
    start_correction_rad_ = std::atan2(correction_sin_sum_, correction_cos_sum_);
    return;
  }
  const Eigen::Vector3d up_body = q.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d axis = std::abs(up_body.y()) <= std::abs(up_body.z())
                                   ? Eigen::Vector3d::UnitY()
                                   : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d horizontal = axis - axis.dot(up_body) * up_body;
  if (horizontal.norm() < 1e-6) return;
  forward_body_ = horizontal.normalized();
  heading_offset_rad_ = GyroHeadingRad() - AzimuthRad(q * forward_body_);
  have_reference_ = true;
}

double OrientationTracker::heading_rad() const {
  Quaternion q;
  if (settings_.heading_reference == HeadingReference::kAbsolute && AbsoluteAttitude(q)) {
    return WrapAngleRad(AzimuthRad(q * Eigen::Vector3d::UnitY()) - settings_.local_rotation_rad);
  }
  if (have_reference_ && settings_.heading_reference == HeadingReference::kAbsoluteStart) {
    return WrapAngleRad(GyroHeadingRad() + start_correction_rad_);
  }
  if (have_reference_ && AbsoluteAttitude(q)) {
    return WrapAngleRad(AzimuthRad(q * forward_body_) + heading_offset_rad_);
  }
  return GyroHeadingRad();
}

bool OrientationTracker::absolute_source_active() const {
  Quaternion q;
  return AbsoluteAttitude(q) &&
         (settings_.heading_reference == HeadingReference::kAbsolute || have_reference_);
}

double OrientationTracker::GyroHeadingRad() const {
  if (settings_.heading_mode == HeadingMode::kVerticalRate) {
    return WrapAngleRad(start_heading_rad_ + vertical_heading_rad_);
  }
  const Quaternion r_world = q_world_b0_ * q_b0_body_ * q_world_b0_.conjugate();
  return WrapAngleRad(start_heading_rad_ + YawRad(r_world));
}

}  // namespace apmap::nav
