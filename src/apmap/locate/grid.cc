#include "apmap/locate/grid.h"

#include <algorithm>
#include <cmath>

namespace apmap::locate {

long long CellKey(double v_m, double cell_m) {
  constexpr double kLimit = 4611686018427387904.0;  // 2^62, exactly representable
  const double k = std::floor(v_m / cell_m);
  if (!(k > -kLimit)) return -static_cast<long long>(kLimit);  // also NaN (never passed)
  if (!(k < kLimit)) return static_cast<long long>(kLimit);
  return static_cast<long long>(k);
}

Box BoundingBox(std::span<const Reading> readings) {
  Box box;
  if (readings.empty()) return box;
  box.min_x_m = box.max_x_m = readings.front().x_m;
  box.min_y_m = box.max_y_m = readings.front().y_m;
  for (const Reading& m : readings) {
    box.min_x_m = std::min(box.min_x_m, m.x_m);
    box.max_x_m = std::max(box.max_x_m, m.x_m);
    box.min_y_m = std::min(box.min_y_m, m.y_m);
    box.max_y_m = std::max(box.max_y_m, m.y_m);
  }
  return box;
}

GridSpec MakeGridSpec(const Box& box, double margin_m, double res_m, std::size_t max_cells) {
  GridSpec spec;
  spec.res_m = res_m;
  const double x0 = std::floor((box.min_x_m - margin_m) / res_m) * res_m;
  const double y0 = std::floor((box.min_y_m - margin_m) / res_m) * res_m;
  const double nx = std::ceil((box.max_x_m + margin_m - x0) / res_m) + 1.0;
  const double ny = std::ceil((box.max_y_m + margin_m - y0) / res_m) + 1.0;
  if (!(nx >= 1.0 && ny >= 1.0) || nx * ny > static_cast<double>(max_cells)) return spec;
  spec.x0_m = x0;
  spec.y0_m = y0;
  spec.nx = static_cast<int>(nx);
  spec.ny = static_cast<int>(ny);
  return spec;
}

}  // namespace apmap::locate
