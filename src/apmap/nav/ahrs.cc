#include "apmap/nav/ahrs.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "apmap/core/units.h"
#include "apmap/nav/initial_attitude.h"

namespace apmap::nav {
namespace {

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("AhrsSettings: ") + what);
}

bool InRange(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

// A correction older than this is not applied any more (the sensor stopped delivering): 0.5 s
// is 25 samples at the 50 Hz of the MS ILC logs.
constexpr double kMaxCorrectionAgeS = 0.5;

}  // namespace

void AhrsSettings::Validate() const {
  Require(InRange(gain_per_s, 0.0, 10.0), "gain_per_s must be in [0, 10]");
  Require(InRange(startup_gain_per_s, gain_per_s, 100.0),
          "startup_gain_per_s must be in [gain_per_s, 100]");
  Require(InRange(startup_s, 0.0, 60.0), "startup_s must be in [0, 60]");
  Require(InRange(accel_tolerance_mps2, 1e-9, 20.0), "accel_tolerance_mps2 must be in (0, 20]");
  Require(InRange(accel_rejection_rad, 1e-9, kPi), "accel_rejection_rad must be in (0, pi]");
  Require(InRange(mag_tolerance_ut, 1e-9, 100.0), "mag_tolerance_ut must be in (0, 100]");
  Require(InRange(dip_tolerance_rad, 1e-9, kPi / 2.0), "dip_tolerance_rad must be in (0, pi/2]");
  Require(InRange(mag_rejection_rad, 1e-9, kPi), "mag_rejection_rad must be in (0, pi]");
  Require(InRange(reference_time_constant_s, 1.0, 1e6),
          "reference_time_constant_s must be in [1, 1e6]");
  Require(InRange(recovery_s, 1e-9, 600.0), "recovery_s must be in (0, 600]");
  Require(std::isfinite(max_gyro_gap_s) && max_gyro_gap_s > 0.0, "max_gyro_gap_s must be > 0");
}

Ahrs::Ahrs(const AhrsSettings& settings) : settings_(settings) {
  settings_.Validate();
  Reset();
}

void Ahrs::Reset() {
  q_world_body_ = Quaternion::Identity();
  accel_error_.setZero();
  mag_error_.setZero();
  last_mag_.setZero();
  have_mag_ = false;
  heading_set_ = false;
  flags_ = AhrsFlags{};
  t_first_s_ = t_last_accel_s_ = t_last_mag_s_ = 0.0;
  have_gyro_ = false;
  t_last_gyro_s_ = 0.0;
  last_omega_.setZero();
  ref_field_ut_ = ref_dip_rad_ = ref_weight_ = 0.0;
  accel_angle_rejected_since_s_ = mag_angle_rejected_since_s_ = -1.0;
}

bool Ahrs::InStartup(double t_s) const {
  return !flags_.initialised || t_s - t_first_s_ < settings_.startup_s;
}

double Ahrs::GainPerS(double t_s) const {
  if (!InStartup(t_s) || settings_.startup_s <= 0.0) return settings_.gain_per_s;
  const double f = std::clamp((t_s - t_first_s_) / settings_.startup_s, 0.0, 1.0);
  return settings_.startup_gain_per_s + f * (settings_.gain_per_s - settings_.startup_gain_per_s);
}

void Ahrs::UpdateGyroscope(double t_s, const Eigen::Vector3d& omega_body_radps) {
  if (!std::isfinite(t_s) || !omega_body_radps.allFinite() ||
      (have_gyro_ && t_s <= t_last_gyro_s_)) {
    ++flags_.dropped_samples;
    return;
  }
  const Eigen::Vector3d omega = omega_body_radps - bias_;
  if (have_gyro_ && flags_.initialised) {
    const double dt = t_s - t_last_gyro_s_;
    if (dt > settings_.max_gyro_gap_s) {
      ++flags_.gyro_gaps;
    } else {
      Eigen::Vector3d correction = Eigen::Vector3d::Zero();
      if (t_s - t_last_accel_s_ <= kMaxCorrectionAgeS) correction += accel_error_;
      if (have_mag_ && t_s - t_last_mag_s_ <= kMaxCorrectionAgeS) correction += mag_error_;
      correction *= GainPerS(t_s);
      q_world_body_ =
          IntegrateGyroTrapezoid(q_world_body_, last_omega_ + correction, omega + correction, dt);
    }
  }
  have_gyro_ = true;
  t_last_gyro_s_ = t_s;
  last_omega_ = omega;
}

void Ahrs::UpdateAccelerometer(double t_s, const Eigen::Vector3d& accel_body_mps2) {
  const double norm = accel_body_mps2.norm();
  if (!std::isfinite(t_s) || !accel_body_mps2.allFinite() ||
      (flags_.initialised && t_s < t_last_accel_s_)) {
    ++flags_.dropped_samples;
    return;
  }
  t_last_accel_s_ = t_s;
  if (norm < 1e-6) {  // free fall or a zero sample: no direction
    accel_error_.setZero();
    flags_.accel_rejected = true;
    ++flags_.accel_rejections;
    return;
  }
  if (!flags_.initialised) {
    const InitialAttitude a = AttitudeFromGravityMagnetic(accel_body_mps2, last_mag_, have_mag_);
    q_world_body_ = a.q_world_body;
    heading_set_ = a.source == AttitudeSource::kGravityMagnetic;
    flags_.initialised = true;
    t_first_s_ = t_s;
  }
  const Eigen::Vector3d a_hat = accel_body_mps2 / norm;
  const Eigen::Vector3d up_body = q_world_body_.conjugate() * Eigen::Vector3d::UnitZ();
  flags_.startup = InStartup(t_s);
  bool accept = true;
  if (!flags_.startup) {
    const bool magnitude_ok = std::abs(norm - kStandardGravity) <= settings_.accel_tolerance_mps2;
    const double angle = std::acos(std::clamp(a_hat.dot(up_body), -1.0, 1.0));
    bool angle_ok = angle <= settings_.accel_rejection_rad;
    if (magnitude_ok && !angle_ok) {
      // A tilt error that lasts is a drifted estimate, not an acceleration: recover.
      if (accel_angle_rejected_since_s_ < 0.0) accel_angle_rejected_since_s_ = t_s;
      if (t_s - accel_angle_rejected_since_s_ > settings_.recovery_s) angle_ok = true;
    } else if (angle_ok) {
      accel_angle_rejected_since_s_ = -1.0;
    }
    accept = magnitude_ok && angle_ok;
  }
  flags_.accel_rejected = !accept;
  if (!accept) {
    ++flags_.accel_rejections;
    accel_error_.setZero();
    return;
  }
  accel_error_ = a_hat.cross(up_body);
}

void Ahrs::UpdateMagnetometer(double t_s, const Eigen::Vector3d& mag_body_ut) {
  if (!std::isfinite(t_s) || !mag_body_ut.allFinite() || (have_mag_ && t_s < t_last_mag_s_)) {
    ++flags_.dropped_samples;
    return;
  }
  const double dt = have_mag_ ? t_s - t_last_mag_s_ : 0.0;
  have_mag_ = true;
  t_last_mag_s_ = t_s;
  last_mag_ = mag_body_ut;
  mag_error_.setZero();
  if (!settings_.use_magnetometer || !flags_.initialised) return;
  const double field = mag_body_ut.norm();
  const Eigen::Vector3d m_world = q_world_body_ * mag_body_ut;
  const double horizontal = std::hypot(m_world.x(), m_world.y());
  if (field < kMinFieldUt || horizontal < 1e-3 * field) {  // no usable direction
    flags_.mag_rejected = true;
    ++flags_.mag_rejections;
    return;
  }
  const double dip = std::atan2(-m_world.z(), horizontal);  // > 0: field points down
  const double yaw_error = std::atan2(m_world.x(), m_world.y());
  if (!heading_set_) {  // first field after the first gravity: set the yaw directly
    q_world_body_ = (QuaternionFromYaw(yaw_error) * q_world_body_).normalized();
    heading_set_ = true;
  }
  flags_.startup = InStartup(t_s);
  flags_.mag_recovering = false;
  bool accept = true;
  if (flags_.startup) {  // learn the reference: running mean
    ref_weight_ += 1.0;
    ref_field_ut_ += (field - ref_field_ut_) / ref_weight_;
    ref_dip_rad_ += (dip - ref_dip_rad_) / ref_weight_;
  } else {
    const bool field_ok = std::abs(field - ref_field_ut_) <= settings_.mag_tolerance_ut &&
                          std::abs(dip - ref_dip_rad_) <= settings_.dip_tolerance_rad;
    bool angle_ok = std::abs(yaw_error) <= settings_.mag_rejection_rad;
    // The recovery timer runs only while the field is plausible and its direction is not.
    if (field_ok && !angle_ok) {
      if (mag_angle_rejected_since_s_ < 0.0) mag_angle_rejected_since_s_ = t_s;
      if (t_s - mag_angle_rejected_since_s_ > settings_.recovery_s) {
        angle_ok = true;
        flags_.mag_recovering = true;
      }
    } else {
      mag_angle_rejected_since_s_ = -1.0;
    }
    accept = field_ok && angle_ok;
    if (accept && dt > 0.0) {  // follow the recent well-behaved field
      const double w = std::min(1.0, dt / settings_.reference_time_constant_s);
      ref_field_ut_ += w * (field - ref_field_ut_);
      ref_dip_rad_ += w * (dip - ref_dip_rad_);
    }
  }
  flags_.mag_rejected = !accept;
  if (!accept) {
    ++flags_.mag_rejections;
    return;
  }
  const Eigen::Vector3d up_body = q_world_body_.conjugate() * Eigen::Vector3d::UnitZ();
  mag_error_ = yaw_error * up_body;
}

double Ahrs::YawOfBodyYRad() const {
  const Eigen::Vector3d y_world = q_world_body_ * Eigen::Vector3d::UnitY();
  return std::atan2(-y_world.x(), y_world.y());
}

}  // namespace apmap::nav
