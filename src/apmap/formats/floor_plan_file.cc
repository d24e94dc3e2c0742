#include "apmap/formats/floor_plan_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "apmap/formats/parse_error.h"

namespace apmap::formats {
namespace {

using Json = nlohmann::json;

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path.string(), 0, "cannot open the file");
  try {
    return Json::parse(in);
  } catch (const Json::exception& e) {
    throw ParseError(path.string(), 0, std::string("not valid JSON: ") + e.what());
  }
}

// A polyline of [x, y, ...] positions; nothing for anything else.
void AddPolyline(const Json& line, std::vector<std::array<double, 2>>& points,
                 std::vector<std::size_t>& breaks) {
  if (!line.is_array()) return;
  for (const Json& p : line) {
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number()) continue;
    points.push_back({p[0].get<double>(), p[1].get<double>()});
  }
  breaks.push_back(points.size());
}

void AddGeometry(const Json& g, std::vector<std::array<double, 2>>& points,
                 std::vector<std::size_t>& breaks) {
  if (!g.is_object() || !g.contains("type") || !g.contains("coordinates")) return;
  const Json& c = g["coordinates"];
  const std::string type = g["type"].is_string() ? g["type"].get<std::string>() : "";
  if (!c.is_array()) return;
  if (type == "LineString") AddPolyline(c, points, breaks);
  if (type == "MultiLineString" || type == "Polygon") {
    for (const Json& line : c) AddPolyline(line, points, breaks);
  }
  if (type == "MultiPolygon") {
    for (const Json& polygon : c) {
      if (!polygon.is_array()) continue;
      for (const Json& ring : polygon) AddPolyline(ring, points, breaks);
    }
  }
}

}  // namespace

std::vector<position::WallSegment> ReadFloorPlanWalls(const std::filesystem::path& path) {
  const Json doc = ReadJson(path);
  std::vector<std::array<double, 2>> points;
  std::vector<std::size_t> breaks;
  if (doc.is_object() && doc.contains("features") && doc["features"].is_array()) {
    for (const Json& f : doc["features"]) {
      if (f.is_object() && f.contains("geometry")) AddGeometry(f["geometry"], points, breaks);
    }
  } else {
    AddGeometry(doc, points, breaks);
  }
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const auto& [x, y] : points) {
    if (!std::isfinite(x) || !std::isfinite(y)) {
      throw ParseError(path.string(), 0, "a coordinate is not finite");
    }
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  if (points.size() < 2) throw ParseError(path.string(), 0, "no line or polygon coordinates");
  const bool degrees = x0 >= -180.0 && x1 <= 180.0 && y0 >= -90.0 && y1 <= 90.0;
  double sx = 1.0, sy = 1.0, ox = 0.0, oy = 0.0;
  if (degrees) {
    const auto info_path = path.parent_path() / "floor_info.json";
    const std::string why =
        "coordinates in degrees need the floor's size in metres: " + info_path.string() +
        " with {\"map_info\": {\"width\", \"height\"}}";
    if (!std::filesystem::exists(info_path)) throw ParseError(path.string(), 0, why);
    const Json info = ReadJson(info_path);
    const Json* map_info =
        info.is_object() && info.contains("map_info") ? &info["map_info"] : nullptr;
    if (map_info == nullptr || !map_info->is_object() || !map_info->contains("width") ||
        !map_info->contains("height") || !(*map_info)["width"].is_number() ||
        !(*map_info)["height"].is_number()) {
      throw ParseError(info_path.string(), 0, "no map_info.width and map_info.height numbers");
    }
    const double width_m = (*map_info)["width"].get<double>();
    const double height_m = (*map_info)["height"].get<double>();
    if (!(width_m > 0.0 && height_m > 0.0 && x1 > x0 && y1 > y0)) {
      throw ParseError(info_path.string(), 0, "the floor's width, height and extent must be > 0");
    }
    sx = width_m / (x1 - x0), sy = height_m / (y1 - y0), ox = x0, oy = y0;
  }
  std::vector<position::WallSegment> walls;
  std::size_t begin = 0;
  for (std::size_t end : breaks) {
    for (std::size_t k = begin + 1; k < end; ++k) {
      walls.push_back({(points[k - 1][0] - ox) * sx, (points[k - 1][1] - oy) * sy,
                       (points[k][0] - ox) * sx, (points[k][1] - oy) * sy});
    }
    begin = end;
  }
  if (walls.empty()) throw ParseError(path.string(), 0, "no wall segments");
  return walls;
}

}  // namespace apmap::formats
