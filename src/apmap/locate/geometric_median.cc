#include "apmap/locate/geometric_median.h"

#include <algorithm>
#include <cmath>

namespace apmap::locate {

Point2 GeometricMedian(std::span<const Point2> points) {
  if (points.empty()) return {};
  Point2 x;
  for (const Point2& p : points) {
    x.x_m += p.x_m / static_cast<double>(points.size());
    x.y_m += p.y_m / static_cast<double>(points.size());
  }
  constexpr double kTolM = 1e-9;
  for (int it = 0; it < 200; ++it) {
    // Vardi–Zhang: a point the iterate sits on contributes no direction of its own.
    double sw = 0.0, sx = 0.0, sy = 0.0, rx = 0.0, ry = 0.0;
    int coincident = 0;
    for (const Point2& p : points) {
      const double d = std::hypot(p.x_m - x.x_m, p.y_m - x.y_m);
      if (d < kTolM) {
        ++coincident;
        continue;
      }
      sw += 1.0 / d;
      sx += p.x_m / d;
      sy += p.y_m / d;
      rx += (p.x_m - x.x_m) / d;
      ry += (p.y_m - x.y_m) / d;
    }
    if (sw == 0.0) return x;  // every point coincides with x
    Point2 t{sx / sw, sy / sw};
    if (coincident > 0) {
      const double r = std::hypot(rx, ry);
      if (r <= coincident) return x;  // x itself is the median
      const double g = std::min(1.0, coincident / r);
      t = {(1.0 - g) * t.x_m + g * x.x_m, (1.0 - g) * t.y_m + g * x.y_m};
    }
    const double step = std::hypot(t.x_m - x.x_m, t.y_m - x.y_m);
    x = t;
    if (step < kTolM) break;
  }
  return x;
}

double MaxDistance(std::span<const Point2> points, Point2 centre) {
  double m = 0.0;
  for (const Point2& p : points)
    m = std::max(m, std::hypot(p.x_m - centre.x_m, p.y_m - centre.y_m));
  return m;
}

}  // namespace apmap::locate
