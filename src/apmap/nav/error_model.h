// Estimated position error of dead reckoning (thesis §8.4, eq. 8.4.1):
//   e(t, d) = max(0, c + k1·t + k2·d)
// t: time since the start of navigation (s); d: the estimated distance from the start point
// (m) — the straight-line distance |p̂(t) − p(0)| between the current estimate and the start,
// not the path length: §8.4 fits "the estimated distance to the start point" and explains
// that the error shrinks again when the walker returns towards the start (Fig. 8.3, 8.4).
// Thesis coefficients, fitted on 140 control points of 10 walks: c = −0.2398 m,
// k1 = 0.0152 m/s, k2 = 0.1081 m/m. The linear model is negative near (0, 0); an error is
// never negative, so it is clamped at 0.
#pragma once

#include <algorithm>

namespace apmap::nav {

struct ErrorModel {
  double c_m = -0.2398;
  double k1_mps = 0.0152;
  double k2 = 0.1081;

  static ErrorModel Thesis() { return ErrorModel{}; }
  void Validate() const;  // finite coefficients; throws std::invalid_argument

  double ErrorM(double t_since_start_s, double distance_from_start_m) const {
    return std::max(0.0, c_m + k1_mps * t_since_start_s + k2 * distance_from_start_m);
  }
};

}  // namespace apmap::nav
