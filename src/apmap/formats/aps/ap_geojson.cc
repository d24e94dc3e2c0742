#include "apmap/formats/aps/ap_geojson.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "apmap/formats/text/file_io.h"

namespace apmap::formats {
namespace {
nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json ApRecordJson(const ApRecord& r) {
  return {{"bssid", r.bssid},
          {"ssid", r.ssid},
          {"floor", r.has_floor ? nlohmann::json(r.floor) : nlohmann::json(nullptr)},
          {"x_m", NumberOrNull(r.x_m)},
          {"y_m", NumberOrNull(r.y_m)},
          {"method", r.method},
          {"a_m2", NumberOrNull(r.a_m2)},
          {"area95_m2", NumberOrNull(r.area95_m2)},
          {"r95_m", NumberOrNull(r.r95_m)},
          {"n_meas", r.n_meas},
          {"flags", r.flags},
          {"c_dbm", NumberOrNull(r.c_dbm)},
          {"n", NumberOrNull(r.n)},
          {"note", r.note}};
}

void WriteApGeoJson(std::ostream& out, const std::vector<ApRecord>& records,
                    const std::optional<GeodeticOrigin>& origin) {
  nlohmann::json doc = {{"type", "FeatureCollection"}, {"features", nlohmann::json::array()}};
  std::optional<GeographicLib::LocalCartesian> frame;
  if (origin) {
    frame.emplace(origin->latitude_deg, origin->longitude_deg, origin->height_m);
  } else {
    doc["apmap_frame"] = "local";
  }
  for (const ApRecord& r : records) {
    if (!r.has_position()) continue;
    nlohmann::json coords;
    if (frame) {
      double lat = 0.0, lon = 0.0, h = 0.0;
      frame->Reverse(r.x_m, r.y_m, 0.0, lat, lon, h);
      coords = {lon, lat};
    } else {
      coords = {r.x_m, r.y_m};
    }
    const nlohmann::json props = ApRecordJson(r);
    doc["features"].push_back({{"type", "Feature"},
                               {"geometry", {{"type", "Point"}, {"coordinates", coords}}},
                               {"properties", props}});
  }
  out << doc.dump(1) << '\n';
}

void WriteApGeoJson(const std::filesystem::path& path, const std::vector<ApRecord>& records,
                    const std::optional<GeodeticOrigin>& origin) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteApGeoJson(out, records, origin); });
}

}  // namespace apmap::formats
