// Physical constants and unit conversions used at the I/O edge. Inside apmap every quantity is
// SI (s, m, rad, m/s², rad/s, µT, dBm); a non-SI value carries its unit in its name.
#pragma once

#include <cmath>
#include <numbers>

namespace apmap {

inline constexpr double kPi = std::numbers::pi;
// Standard gravity (m/s²), ISO 80000-3; the thesis uses g = 9.81 (§3.2.2, §4.1).
inline constexpr double kStandardGravity = 9.80665;

constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

// Wraps an angle to (-π, π].
inline double WrapAngleRad(double angle_rad) {
  double wrapped = std::remainder(angle_rad, 2.0 * kPi);
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

}  // namespace apmap
