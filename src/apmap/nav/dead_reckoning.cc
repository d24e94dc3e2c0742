#include "apmap/nav/dead_reckoning.h"

#include <cmath>

namespace apmap::nav {

void DeadReckoning::Step(double heading_rad, double length_m) {
  if (!std::isfinite(heading_rad) || !std::isfinite(length_m)) return;
  position_m_ += length_m * Eigen::Vector2d(-std::sin(heading_rad), std::cos(heading_rad));
  path_length_m_ += std::abs(length_m);
  ++steps_;
}

void DeadReckoning::Reset(const Eigen::Vector2d& start_m) {
  start_m_ = start_m;
  position_m_ = start_m;
  path_length_m_ = 0.0;
  steps_ = 0;
}

}  // namespace apmap::nav
