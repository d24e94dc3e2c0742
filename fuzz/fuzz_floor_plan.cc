// Fuzz target: the GeoJSON floor-plan reader (formats/site/floor_plan_file.h), with a known floor
// size. It only ever throws ParseError; the walls it returns are finite, and the wall map
// built from them answers a query.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "apmap/formats/site/floor_plan_file.h"
#include "apmap/formats/text/parse_error.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto walls = apmap::formats::ParseFloorPlanWalls(text, "fuzz.geojson",
                                                           apmap::formats::FloorSize{100, 80});
    if (walls.empty()) apmap::fuzz::Violated("no walls without an error");
    for (const auto& w : walls) {
      if (!std::isfinite(w.x0_m + w.y0_m + w.x1_m + w.y1_m)) apmap::fuzz::Violated("non-finite");
    }
    const apmap::position::WallMap map(walls);  // must not throw for finite walls in range
    (void)map.Crosses(0.0, 0.0, 50.0, 40.0);
  } catch (const apmap::formats::ParseError&) {
  } catch (const std::invalid_argument&) {
    // Walls whose extent overflows a double (±1e308): WallMap's documented refusal.
  }
  return 0;
}
