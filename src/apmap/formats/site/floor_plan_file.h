// The walls of a floor plan from a GeoJSON file (RFC 7946), for the particle filter's map
// constraint (position/wall_map.h; issue 10). Every edge of every Polygon and MultiPolygon ring
// and every LineString / MultiLineString piece is a wall (the MS ILC geojson_map.json: the
// floor's outline and each shop's outline; corridors are what lies between them).
//
// Coordinates: a plan in planar metres is taken as the AP map's local frame. A plan in degrees
// (all coordinates within |lon| ≤ 180, |lat| ≤ 90, as the MS ILC files) needs the floor's size
// in metres: floor_info.json beside the file ({"map_info": {"width", "height"}}, MS ILC); the
// bounding box of all coordinates is then mapped linearly onto [0, width] × [0, height] — the
// MS ILC convention (the waypoints are metres from the plan's lower-left corner; checked on
// site 2 F4: the box spans 236.7 × 218.3 m by the local Earth radius against 236.7 × 219.7 m
// given, and none of the 131 waypoints of the 18 walks lies inside a shop).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "apmap/position/wall_map.h"

namespace apmap::formats {

// The floor's size in metres (floor_info.json's map_info), for a plan in degrees.
struct FloorSize {
  double width_m = 0.0, height_m = 0.0;
};

// The floor's image beside the plan, for plots: floor_image.png and floor_info.json (MS ILC),
// the image spanning [0, width] × [0, height] m — the frame the plan's walls are mapped onto.
// nullopt when either file is absent or unusable (a plot's background is never an error).
struct FloorImage {
  std::filesystem::path png;
  FloorSize size;
};
std::optional<FloorImage> FindFloorImage(const std::filesystem::path& plan);

// Throws ParseError ("file: reason") for unreadable JSON, no walls, or degrees without a
// usable floor_info.json.
std::vector<position::WallSegment> ReadFloorPlanWalls(const std::filesystem::path& path);

// The same on the text of a plan (name: for messages); size: the floor's size when known
// (a plan in degrees without it is a ParseError). Never throws anything but ParseError.
std::vector<position::WallSegment> ParseFloorPlanWalls(std::string_view json_text,
                                                       const std::string& name,
                                                       const std::optional<FloorSize>& size);

}  // namespace apmap::formats
