// Physically possible phone sensor samples: anything outside is a corrupt sample, dropped and
// counted (never passed to a filter, where one 1e160 sample turns the heading into NaN for
// the rest of the walk).
//
// Per axis, with margin over the widest full-scale ranges of phone MEMS parts (accelerometers
// ±2…16 g, gyroscopes ±125…4000 °/s, magnetometers ±4900 µT, e.g. AK09918's ±4912 µT):
//   accelerometer |a_i| ≤ 32 g = 313.8 m/s², gyroscope |ω_i| ≤ 80 rad/s (4584 °/s),
//   magnetometer |m_i| ≤ 10 000 µT.
// Time: a sample more than kMaxTimeJumpS after the latest accepted one (a clock jump: a phone
// log has no hour-long silence between consecutive samples of one stream) is dropped and
// counted; samples that continue the old clock are kept, and if the clock really moved on,
// the rest of the log is dropped and counted instead of being dead-reckoned across the jump.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace apmap {

inline constexpr double kMaxAccelMps2 = 32.0 * 9.80665;
inline constexpr double kMaxGyroRadps = 80.0;
inline constexpr double kMaxMagUt = 10000.0;
inline constexpr double kMaxTimeJumpS = 3600.0;

// Finite, and every axis within ±limit.
inline bool WithinRange(const Eigen::Vector3d& v, double limit) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= limit;
}

}  // namespace apmap
