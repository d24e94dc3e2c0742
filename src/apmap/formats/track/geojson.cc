#include "apmap/formats/track/geojson.h"

#include <cmath>
#include <stdexcept>

#include "apmap/formats/text/file_io.h"

namespace apmap::formats {

GeoJsonFrame::GeoJsonFrame(const GeoJsonOptions& options) : options_(options) {
  const bool has_lat = !std::isnan(options.origin_lat_deg);
  const bool has_lon = !std::isnan(options.origin_lon_deg);
  if (has_lat != has_lon) {
    throw std::invalid_argument("GeoJsonOptions: give both origin_lat_deg and origin_lon_deg");
  }
  if (!has_lat) return;
  if (!(std::abs(options.origin_lat_deg) <= 90.0 && std::abs(options.origin_lon_deg) <= 180.0)) {
    throw std::invalid_argument("GeoJsonOptions: origin out of range (|lat| <= 90, |lon| <= 180)");
  }
  projection_.emplace(options.origin_lat_deg, options.origin_lon_deg, 0.0);
}

nlohmann::json GeoJsonFrame::Position(double x_m, double y_m) const {
  if (!projection_) return nlohmann::json::array({x_m, y_m});
  double lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0;
  projection_->Reverse(x_m, y_m, 0.0, lat_deg, lon_deg, height_m);
  return nlohmann::json::array({lon_deg, lat_deg});  // RFC 7946: longitude first
}

void GeoJsonFrame::Describe(nlohmann::json& collection) const {
  if (!projection_) {
    collection["apmap_coordinates"] = "local-metres";
    return;
  }
  collection["apmap_coordinates"] = "wgs84";
  collection["apmap_origin"] = {{"lat_deg", options_.origin_lat_deg},
                                {"lon_deg", options_.origin_lon_deg}};
}

nlohmann::json PointFeature(const GeoJsonFrame& frame, double x_m, double y_m,
                            nlohmann::json properties) {
  return {{"type", "Feature"},
          {"geometry", {{"type", "Point"}, {"coordinates", frame.Position(x_m, y_m)}}},
          {"properties", std::move(properties)}};
}

nlohmann::json TrackToGeoJson(const std::vector<TrajectoryRow>& trajectory,
                              const std::vector<Measurement>& measurements,
                              const std::vector<TruthPoint>& truth, const GeoJsonOptions& options) {
  const GeoJsonFrame frame(options);
  nlohmann::json features = nlohmann::json::array();
  if (trajectory.size() == 1) {
    const TrajectoryRow& row = trajectory.front();
    features.push_back(PointFeature(frame, row.x_m, row.y_m,
                                    {{"kind", "trajectory"},
                                     {"t_start_s", row.t_s},
                                     {"t_end_s", row.t_s},
                                     {"steps", row.steps}}));
  } else if (trajectory.size() > 1) {  // RFC 7946: a LineString has two or more positions
    nlohmann::json line = nlohmann::json::array();
    for (const TrajectoryRow& row : trajectory) line.push_back(frame.Position(row.x_m, row.y_m));
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "LineString"}, {"coordinates", std::move(line)}}},
                        {"properties",
                         {{"kind", "trajectory"},
                          {"t_start_s", trajectory.front().t_s},
                          {"t_end_s", trajectory.back().t_s},
                          {"steps", trajectory.back().steps}}}});
  }
  for (const Measurement& m : measurements) {
    features.push_back(PointFeature(frame, m.x_m, m.y_m,
                                    {{"kind", "measurement"},
                                     {"t_s", m.t_s},
                                     {"bssid", m.bssid},
                                     {"ssid", m.ssid},
                                     {"rssi_dbm", m.rssi_dbm},
                                     {"e_m", m.e_m}}));
  }
  for (const TruthPoint& point : truth) {
    nlohmann::json properties = {{"kind", "truth"}, {"t_s", point.t_s}};
    properties["floor"] = point.has_floor ? nlohmann::json(point.floor) : nlohmann::json(nullptr);
    features.push_back(PointFeature(frame, point.x_m, point.y_m, std::move(properties)));
  }
  nlohmann::json collection = {{"type", "FeatureCollection"}, {"features", std::move(features)}};
  frame.Describe(collection);
  return collection;
}

void WriteGeoJson(std::ostream& out, const nlohmann::json& document) {
  // Replace invalid UTF-8 (an SSID is arbitrary bytes) rather than throw half-way through.
  out << document.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
}

void WriteGeoJson(const std::filesystem::path& path, const nlohmann::json& document) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteGeoJson(out, document); });
}

}  // namespace apmap::formats
