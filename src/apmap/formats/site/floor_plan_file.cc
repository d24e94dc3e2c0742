#include "apmap/formats/site/floor_plan_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "apmap/formats/text/parse_error.h"

namespace apmap::formats {
namespace {

using Json = nlohmann::json;

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path.string(), 0, "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json ParseJson(std::string_view text, const std::string& name) {
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {
    throw ParseError(name, 0, std::string("not valid JSON: ") + e.what());
  }
}

// floor_info.json beside the plan, when there is one.
std::optional<FloorSize> ReadFloorSize(const std::filesystem::path& plan) {
  const auto info_path = plan.parent_path() / "floor_info.json";
  if (!std::filesystem::exists(info_path)) return std::nullopt;
  const Json info = ParseJson(ReadText(info_path), info_path.string());
  const Json* map_info =
      info.is_object() && info.contains("map_info") ? &info["map_info"] : nullptr;
  if (map_info == nullptr || !map_info->is_object() || !map_info->contains("width") ||
      !map_info->contains("height") || !(*map_info)["width"].is_number() ||
      !(*map_info)["height"].is_number()) {
    throw ParseError(info_path.string(), 0, "no map_info.width and map_info.height numbers");
  }
  return FloorSize{(*map_info)["width"].get<double>(), (*map_info)["height"].get<double>()};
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
  const std::string text = ReadText(path);
  return ParseFloorPlanWalls(text, path.string(), ReadFloorSize(path));
}

std::vector<position::WallSegment> ParseFloorPlanWalls(std::string_view json_text,
                                                       const std::string& name,
                                                       const std::optional<FloorSize>& size) {
  const Json doc = ParseJson(json_text, name);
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
      throw ParseError(name, 0, "a coordinate is not finite");
    }
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  if (points.size() < 2) throw ParseError(name, 0, "no line or polygon coordinates");
  const bool degrees = x0 >= -180.0 && x1 <= 180.0 && y0 >= -90.0 && y1 <= 90.0;
  double sx = 1.0, sy = 1.0, ox = 0.0, oy = 0.0;
  if (degrees) {
    if (!size) {
      throw ParseError(name, 0,
                       "coordinates in degrees need the floor's size in metres: floor_info.json "
                       "beside the plan, with {\"map_info\": {\"width\", \"height\"}}");
    }
    if (!(size->width_m > 0.0 && size->height_m > 0.0 && std::isfinite(size->width_m) &&
          std::isfinite(size->height_m) && x1 > x0 && y1 > y0)) {
      throw ParseError(name, 0, "the floor's width, height and extent must be finite and > 0");
    }
    sx = size->width_m / (x1 - x0), sy = size->height_m / (y1 - y0), ox = x0, oy = y0;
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
  if (walls.empty()) throw ParseError(name, 0, "no wall segments");
  return walls;
}

std::optional<FloorImage> FindFloorImage(const std::filesystem::path& plan) {
  const auto png = plan.parent_path() / "floor_image.png";
  std::error_code error;
  if (!std::filesystem::is_regular_file(png, error)) return std::nullopt;
  try {
    const std::optional<FloorSize> size = ReadFloorSize(plan);
    if (!size || !(size->width_m > 0.0) || !(size->height_m > 0.0) ||
        !std::isfinite(size->width_m + size->height_m)) {
      return std::nullopt;
    }
    return FloorImage{png, *size};
  } catch (const ParseError&) {
    return std::nullopt;
  }
}

}  // namespace apmap::formats
