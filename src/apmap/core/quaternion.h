// Rotation helpers on Eigen quaternions (thesis §2.6).
//
// Convention (docs/notation.md): Hamilton quaternions, written (w, x, y, z). A quaternion named
// q_a_b rotates vectors expressed in frame b into frame a: v_a = q_a_b ⊙ v_b ⊙ q_a_b⁻¹
// (`Rotate(q_a_b, v_b)`). Composition chains frames: q_a_c = q_a_b ⊙ q_b_c. A body-frame
// increment Δq is applied on the right, q_new = q ⊙ Δq (thesis eq. 2.6.4).
//
// Rotation vector r (rad): axis r/|r|, angle |r|; q = (cos(|r|/2), r/|r|·sin(|r|/2)) (§2.6.2).
#pragma once

#include <Eigen/Geometry>

namespace apmap {

using Quaternion = Eigen::Quaterniond;
using Vector3 = Eigen::Vector3d;

// Quaternion of the rotation vector r_rad (§2.6.2). Exact for any |r|; uses the Taylor series
// of sin(x)/x below 1e-4 rad so tiny increments keep full precision.
Quaternion QuaternionFromRotationVector(const Vector3& r_rad);

// Inverse of QuaternionFromRotationVector: the rotation vector (angle in [0, π]) of q.
Vector3 RotationVectorFromQuaternion(const Quaternion& q);

// v_a = q_a_b ⊙ v_b ⊙ q_a_b⁻¹ for unit q_a_b.
inline Vector3 Rotate(const Quaternion& q_a_b, const Vector3& v_b) { return q_a_b * v_b; }

// q_a_c = q_a_b ⊙ q_b_c: rotate first by q_b_c, then by q_a_b (§2.6.2).
inline Quaternion Compose(const Quaternion& q_a_b, const Quaternion& q_b_c) {
  return q_a_b * q_b_c;
}

// Rotation about +z by yaw_rad (counter-clockwise seen from above).
Quaternion QuaternionFromYaw(double yaw_rad);

// Yaw of q_a_b: the angle, in the xy-plane of frame a, of the body x axis rotated into a,
// θ = atan2(h_y, h_x) with h = q ⊙ x̂ ⊙ q⁻¹ (thesis §7.1.3). In (-π, π]. When the rotated x
// axis is (nearly) vertical the body y axis is used instead so the result stays defined.
double YawRad(const Quaternion& q_a_b);

// One trapezoid step of gyroscope integration (thesis §7.1.2): r = dt·(ω₀ + ω₁)/2 in the body
// frame, q_new = q ⊙ q(r), renormalised. omega in rad/s, dt_s in seconds (≥ 0).
Quaternion IntegrateGyroTrapezoid(const Quaternion& q_local_body, const Vector3& omega0_body,
                                  const Vector3& omega1_body, double dt_s);

}  // namespace apmap
