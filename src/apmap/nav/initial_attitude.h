// Initial attitude of the phone from gravity and the magnetic field (thesis §7.1.1).
//
// With g_b the mean specific force (points up when the phone is not accelerating) and m_b the
// mean magnetic field, both in body coordinates, the world (ENU, magnetic north) axes
// expressed in the body frame are
//   z_w = g_b/|g_b|,  x_w = (m_b × g_b)/|m_b × g_b|,  y_w = z_w × x_w,
// so R = [x_w y_w z_w] maps world coordinates into body coordinates and q_world_body is the
// quaternion of Rᵀ (it rotates body vectors into the world frame).
//
// Without a magnetometer, or when m_b is too weak or nearly parallel to g_b (a disturbed or
// absent field), the attitude is levelled from gravity alone with yaw 0: x_w is the body x
// axis (or, if that is nearly vertical, the body y axis rotated −90°) projected on the
// horizontal plane. `AttitudeSource` says which one was used.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "apmap/core/quaternion.h"

namespace apmap::nav {

enum class AttitudeSource {
  kNone,             // no accelerometer sample yet: identity
  kGravityOnly,      // levelled from gravity, yaw 0 (no or degenerate magnetometer)
  kGravityMagnetic,  // thesis §7.1.1: gravity + magnetic north
};

struct InitialAttitude {
  Quaternion q_world_body = Quaternion::Identity();
  AttitudeSource source = AttitudeSource::kNone;
};

// The magnetometer is degenerate when |m| < kMinFieldUt or the angle between m and g is below
// kMinMagGravityAngleRad (then m × g carries no direction). 5 µT is a tenth of the weakest
// geomagnetic field on earth (~22 µT); 10° is far below the smallest angle between the
// geomagnetic field and the vertical (90° − the largest inclination, ~0° only at the
// magnetic poles).
inline constexpr double kMinFieldUt = 5.0;
inline constexpr double kMinMagGravityAngleRad = 10.0 * 3.14159265358979323846 / 180.0;

// Attitude from one gravity vector (m/s², body; any non-zero length) and a magnetic field
// (µT, body). has_mag = false forces gravity-only levelling. A zero or non-finite gravity
// vector gives identity with source kNone.
InitialAttitude AttitudeFromGravityMagnetic(const Eigen::Vector3d& gravity_body,
                                            const Eigen::Vector3d& mag_body, bool has_mag);

}  // namespace apmap::nav
