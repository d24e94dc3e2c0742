#include "apmap/server/site_frame.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <numbers>

namespace apmap::server {
namespace {

double Rad(double deg) { return deg * std::numbers::pi / 180.0; }

}  // namespace

LocalPoint ToLocal(const storage::Site& site, double latitude_deg, double longitude_deg) {
  const GeographicLib::LocalCartesian frame(site.origin_lat_deg, site.origin_lon_deg,
                                            site.origin_height_m);
  double e = 0.0, n = 0.0, u = 0.0;
  frame.Forward(latitude_deg, longitude_deg, site.origin_height_m, e, n, u);
  const double c = std::cos(Rad(site.rotation_deg)), s = std::sin(Rad(site.rotation_deg));
  return {c * e + s * n, -s * e + c * n};
}

void ToWgs84(const storage::Site& site, LocalPoint p, double& latitude_deg, double& longitude_deg) {
  const GeographicLib::LocalCartesian frame(site.origin_lat_deg, site.origin_lon_deg,
                                            site.origin_height_m);
  const double c = std::cos(Rad(site.rotation_deg)), s = std::sin(Rad(site.rotation_deg));
  const double e = c * p.x_m - s * p.y_m, n = s * p.x_m + c * p.y_m;
  double h = 0.0;
  frame.Reverse(e, n, 0.0, latitude_deg, longitude_deg, h);
}

const storage::Site* SiteHolding(const std::vector<storage::Site>& sites, double latitude_deg,
                                 double longitude_deg, LocalPoint* local) {
  const storage::Site* best = nullptr;
  double best_d = 0.0;
  LocalPoint best_p;
  for (const storage::Site& site : sites) {
    const LocalPoint p = ToLocal(site, latitude_deg, longitude_deg);
    const double d = std::hypot(p.x_m, p.y_m);
    if (d <= site.extent_m && (best == nullptr || d < best_d)) {
      best = &site;
      best_d = d;
      best_p = p;
    }
  }
  if (best != nullptr && local != nullptr) *local = best_p;
  return best;
}

}  // namespace apmap::server
