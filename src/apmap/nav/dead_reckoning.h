// Step-and-heading dead reckoning (thesis §8.1): at each step event i,
//   p(i) = p(i−1) + l_s · (−sin α_i, cos α_i)
// with α_i the latest heading (counter-clockwise from local north, y) and l_s the step length,
// p in local-frame metres (x east-ish, y north-ish). The start position p(0) is given (§8.2).
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace apmap::nav {

class DeadReckoning {
 public:
  explicit DeadReckoning(const Eigen::Vector2d& start_m = Eigen::Vector2d::Zero())
      : start_m_(start_m), position_m_(start_m) {}

  // Never throws; a non-finite heading or length leaves the position unchanged.
  void Step(double heading_rad, double length_m);

  const Eigen::Vector2d& position_m() const { return position_m_; }
  const Eigen::Vector2d& start_m() const { return start_m_; }
  double distance_from_start_m() const { return (position_m_ - start_m_).norm(); }
  double path_length_m() const { return path_length_m_; }
  std::int64_t steps() const { return steps_; }

  void Reset(const Eigen::Vector2d& start_m);

 private:
  Eigen::Vector2d start_m_;
  Eigen::Vector2d position_m_;
  double path_length_m_ = 0.0;
  std::int64_t steps_ = 0;
};

}  // namespace apmap::nav
