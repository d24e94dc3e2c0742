// The geometric median of a few points: argmin_x Σ_k |x − p_k| (Weiszfeld 1937, with the
// Vardi–Zhang 2000 guard when an iterate lands on a point). With three points it is the
// Fermat point: robust to any one of them being far off (breakdown point 1/2), which is why
// the default estimator combines its votes with it (field_estimator.h, docs/locate.md).
#pragma once

#include <span>

namespace apmap::locate {

struct Point2 {
  double x_m = 0.0, y_m = 0.0;
};

// Empty input gives (0, 0). Converges to 1e-9 m or stops after 200 iterations.
Point2 GeometricMedian(std::span<const Point2> points);

// max_k |p_k − centre|
double MaxDistance(std::span<const Point2> points, Point2 centre);

}  // namespace apmap::locate
