// AP estimates as GeoJSON (RFC 7946): one Point feature per AP with a position, the aps.csv
// columns as properties. With a geodetic origin (latitude, longitude, height of the local
// frame's origin, local frame = east/north) the coordinates are WGS84 [lon, lat] through
// GeographicLib::LocalCartesian; without one they are local [x_m, y_m] and the collection
// carries "apmap_frame": "local" (not RFC 7946 conformant, said so in the file).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <vector>

#include "apmap/formats/aps/ap_files.h"

namespace apmap::formats {

// The columns of one aps.csv row as JSON (non-finite numbers as null): the properties of a
// GeoJSON feature and the per-AP object of `apmap locate --json`.
nlohmann::json ApRecordJson(const ApRecord& record);

struct GeodeticOrigin {
  double latitude_deg = 0.0, longitude_deg = 0.0, height_m = 0.0;
};

void WriteApGeoJson(std::ostream& out, const std::vector<ApRecord>& records,
                    const std::optional<GeodeticOrigin>& origin);
void WriteApGeoJson(const std::filesystem::path& path, const std::vector<ApRecord>& records,
                    const std::optional<GeodeticOrigin>& origin);

}  // namespace apmap::formats
