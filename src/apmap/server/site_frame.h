// WGS84 ↔ a site's local frame (thesis ch. 5): GeographicLib::LocalCartesian gives east/north
// metres about the site's origin on its tangent plane (Karney 2011); the local frame is that
// east-north frame rotated by the site's rotation θ about z (counter-clockwise,
// docs/notation.md), so a point's local coordinates are
//   x = cos θ · e + sin θ · n,   y = −sin θ · e + cos θ · n.
// A point belongs to the site when its horizontal distance from the origin is ≤ extent_m.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "apmap/storage/store.h"

namespace apmap::server {

struct LocalPoint {
  double x_m = 0.0, y_m = 0.0;
};

LocalPoint ToLocal(const storage::Site& site, double latitude_deg, double longitude_deg);
void ToWgs84(const storage::Site& site, LocalPoint p, double& latitude_deg, double& longitude_deg);

// The site holding the point (the nearest origin among those whose extent holds it), or none.
const storage::Site* SiteHolding(const std::vector<storage::Site>& sites, double latitude_deg,
                                 double longitude_deg, LocalPoint* local = nullptr);

}  // namespace apmap::server
