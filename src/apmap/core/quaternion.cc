#include "apmap/core/quaternion.h"

#include <cmath>

#include "apmap/core/units.h"

namespace apmap {

Quaternion QuaternionFromRotationVector(const Vector3& r_rad) {
  const double angle = r_rad.norm();
  const double half = 0.5 * angle;
  // sin(half)/angle: series below 1e-4 rad, where the direct quotient loses digits.
  double sin_half_over_angle = 0.0;
  if (angle < 1e-4) {
    sin_half_over_angle = 0.5 - angle * angle / 48.0;
  } else {
    sin_half_over_angle = std::sin(half) / angle;
  }
  const Vector3 v = r_rad * sin_half_over_angle;
  return Quaternion(std::cos(half), v.x(), v.y(), v.z());
}

Vector3 RotationVectorFromQuaternion(const Quaternion& q_in) {
  Quaternion q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // same rotation, angle in [0, π]
  const double sin_half = q.vec().norm();
  const double angle = 2.0 * std::atan2(sin_half, q.w());
  if (sin_half < 1e-12) return 2.0 * q.vec();  // first-order limit
  return q.vec() * (angle / sin_half);
}

Quaternion QuaternionFromYaw(double yaw_rad) {
  return Quaternion(std::cos(0.5 * yaw_rad), 0.0, 0.0, std::sin(0.5 * yaw_rad));
}

double YawRad(const Quaternion& q_a_b) {
  const Vector3 h = q_a_b * Vector3::UnitX();
  if (std::hypot(h.x(), h.y()) > 1e-6) return std::atan2(h.y(), h.x());
  // Body x axis vertical: the yaw of the body y axis is 90° ahead of the x axis' yaw.
  const Vector3 hy = q_a_b * Vector3::UnitY();
  return WrapAngleRad(std::atan2(hy.y(), hy.x()) - 0.5 * kPi);
}

Quaternion IntegrateGyroTrapezoid(const Quaternion& q_local_body, const Vector3& omega0_body,
                                  const Vector3& omega1_body, double dt_s) {
  const Vector3 r_body = 0.5 * dt_s * (omega0_body + omega1_body);
  return (q_local_body * QuaternionFromRotationVector(r_body)).normalized();
}

}  // namespace apmap
