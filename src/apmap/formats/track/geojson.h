// GeoJSON (RFC 7946) output of a track: a FeatureCollection with the trajectory as a LineString
// (properties: kind "trajectory", t_start_s, t_end_s, steps) and one Point per measurement (kind
// "measurement", t_s, bssid, ssid, rssi_dbm, e_m) and per ground-truth point (kind "truth", t_s,
// floor). Written with nlohmann-json.
//
// Coordinates: without an origin, positions are local-frame metres [x_m, y_m] and the collection
// carries the foreign member "apmap_coordinates": "local-metres" — fine for apmap's own plots
// and for viewers that take planar coordinates, but not WGS84, so a web map would misplace them.
// With an origin (WGS84 latitude/longitude of the local frame's (0, 0)), each position is
// converted with GeographicLib::LocalCartesian (x east, y north, height 0) to [longitude,
// latitude] in degrees, "apmap_coordinates": "wgs84" and "apmap_origin": {lat_deg, lon_deg}. The
// conversion assumes the local frame's x axis points east (true for IPIN logs read with the same
// origin; an MS ILC floor-plan frame is not geo-referenced).
#pragma once

#include <GeographicLib/LocalCartesian.hpp>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <vector>

#include "apmap/core/measurement.h"
#include "apmap/core/samples.h"
#include "apmap/formats/track/trajectory_csv.h"

namespace apmap::formats {

struct GeoJsonOptions {
  // WGS84 degrees of the local frame's origin; both NaN (default) = write local metres.
  // Latitude in [-90, 90], longitude in [-180, 180]; else std::invalid_argument.
  double origin_lat_deg = std::numeric_limits<double>::quiet_NaN();
  double origin_lon_deg = std::numeric_limits<double>::quiet_NaN();
};

// Turns local positions into GeoJSON positions per the options (validated here, once).
class GeoJsonFrame {
 public:
  explicit GeoJsonFrame(const GeoJsonOptions& options);
  nlohmann::json Position(double x_m, double y_m) const;
  // Adds "apmap_coordinates" (and "apmap_origin") to a FeatureCollection.
  void Describe(nlohmann::json& collection) const;

 private:
  std::optional<GeographicLib::LocalCartesian> projection_;
  GeoJsonOptions options_;
};

// A Feature with a Point geometry at (x_m, y_m); for other layers' points (e.g. AP estimates).
nlohmann::json PointFeature(const GeoJsonFrame& frame, double x_m, double y_m,
                            nlohmann::json properties);

nlohmann::json TrackToGeoJson(const std::vector<TrajectoryRow>& trajectory,
                              const std::vector<Measurement>& measurements,
                              const std::vector<TruthPoint>& truth,
                              const GeoJsonOptions& options = {});

// Writes document compactly, one trailing newline.
void WriteGeoJson(std::ostream& out, const nlohmann::json& document);
void WriteGeoJson(const std::filesystem::path& path, const nlohmann::json& document);

}  // namespace apmap::formats
