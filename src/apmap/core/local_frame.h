// The extent of a site's local frame (thesis ch. 5: positions are x east, y north, in metres on
// the tangent plane at the site's origin). 100 km from the origin the plane departs from the
// ellipsoid by ~8 m horizontally (d³/3R², R the Earth's radius) and no building is that large,
// so a larger coordinate is a corrupt row (one x of 1e308 made a centroid print 300 digits or
// inf); the bound also keeps every search box finite. Shared by the AP estimators' input
// hygiene, the AP map the phones are positioned with, and the server's site extent check.
#pragma once

#include <cmath>

namespace apmap {

inline constexpr double kMaxLocalCoordinateM = 1e5;

// |x| and |y| finite and within kMaxLocalCoordinateM.
inline bool WithinLocalFrame(double x_m, double y_m) {
  return std::abs(x_m) <= kMaxLocalCoordinateM && std::abs(y_m) <= kMaxLocalCoordinateM;
}

}  // namespace apmap
