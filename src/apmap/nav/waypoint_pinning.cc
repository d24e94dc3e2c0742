#include "apmap/nav/waypoint_pinning.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace apmap::nav {
namespace {

// p̂(t): linear in time between trajectory points, held at the ends.
Eigen::Vector2d Interpolate(const std::vector<TimedPosition>& trajectory, double t_s) {
  if (t_s <= trajectory.front().t_s) return {trajectory.front().x_m, trajectory.front().y_m};
  if (t_s >= trajectory.back().t_s) return {trajectory.back().x_m, trajectory.back().y_m};
  const auto it = std::upper_bound(trajectory.begin(), trajectory.end(), t_s,
                                   [](double t, const TimedPosition& p) { return t < p.t_s; });
  const TimedPosition& b = *it;
  const TimedPosition& a = *(it - 1);
  const double span = b.t_s - a.t_s;
  const double f = span > 0.0 ? (t_s - a.t_s) / span : 1.0;
  return {a.x_m + f * (b.x_m - a.x_m), a.y_m + f * (b.y_m - a.y_m)};
}

}  // namespace

WaypointPinning::WaypointPinning(const std::vector<TimedPosition>& trajectory,
                                 const std::vector<TruthPoint>& truth,
                                 const WaypointPinningSettings& settings)
    : settings_(settings) {
  if (!(settings_.min_segment_m > 0.0) || !(settings_.max_scale > 1.0)) {
    throw std::invalid_argument("WaypointPinningSettings: min_segment_m > 0, max_scale > 1");
  }
  settings_.error_model.Validate();
  if (trajectory.empty() || truth.empty()) return;
  for (const TruthPoint& w : truth) {
    if (!t_s_.empty() && w.t_s <= t_s_.back()) continue;  // time order, as every reader gives
    t_s_.push_back(w.t_s);
    w_.emplace_back(w.x_m, w.y_m);
    p_hat_.push_back(Interpolate(trajectory, w.t_s));
  }
  for (std::size_t j = 0; j + 1 < t_s_.size(); ++j) {
    Segment s{t_s_[j], t_s_[j + 1], p_hat_[j], p_hat_[j + 1], w_[j], w_[j + 1], false, 1.0, 0.0};
    const Eigen::Vector2d dp = s.p1 - s.p0;
    const Eigen::Vector2d dw = s.w1 - s.w0;
    const double n2 = dp.squaredNorm();
    if (dp.norm() >= settings_.min_segment_m) {
      // (dw / dp) as complex numbers.
      s.cos_s = (dw.x() * dp.x() + dw.y() * dp.y()) / n2;
      s.sin_s = (dw.y() * dp.x() - dw.x() * dp.y()) / n2;
      const double scale = std::hypot(s.cos_s, s.sin_s);
      s.similarity = scale <= settings_.max_scale && scale >= 1.0 / settings_.max_scale;
    }
    segments_.push_back(s);
  }
  usable_ = true;
}

Eigen::Vector2d WaypointPinning::Apply(double t_s, const Eigen::Vector2d& p) const {
  if (!usable_) return p;
  if (segments_.empty() || t_s <= t_s_.front()) return p + (w_.front() - p_hat_.front());
  if (t_s >= t_s_.back()) return p + (w_.back() - p_hat_.back());
  const auto it = std::upper_bound(t_s_.begin(), t_s_.end(), t_s);
  const Segment& s = segments_[static_cast<std::size_t>(it - t_s_.begin()) - 1];
  if (s.similarity) {
    const Eigen::Vector2d d = p - s.p0;
    return s.w0 +
           Eigen::Vector2d(s.cos_s * d.x() - s.sin_s * d.y(), s.sin_s * d.x() + s.cos_s * d.y());
  }
  const double f = (t_s - s.t0_s) / (s.t1_s - s.t0_s);
  return p + (1.0 - f) * (s.w0 - s.p0) + f * (s.w1 - s.p1);
}

double WaypointPinning::ErrorM(double t_s, const Eigen::Vector2d& p_pinned) const {
  if (!usable_) return 0.0;
  const auto it = std::lower_bound(t_s_.begin(), t_s_.end(), t_s);
  std::size_t k = static_cast<std::size_t>(it - t_s_.begin());
  if (k == t_s_.size() || (k > 0 && t_s - t_s_[k - 1] < t_s_[k] - t_s)) k = k == 0 ? 0 : k - 1;
  return settings_.error_model.ErrorM(std::abs(t_s - t_s_[k]), (p_pinned - w_[k]).norm());
}

void PinToWaypoints(const WaypointPinning& pinning, std::vector<TrajectoryPoint>& steps,
                    std::vector<Measurement>& measurements) {
  if (!pinning.usable()) return;
  for (TrajectoryPoint& p : steps) {
    p.position_m = pinning.Apply(p.t_s, p.position_m);
    p.error_m = pinning.ErrorM(p.t_s, p.position_m);
  }
  for (Measurement& m : measurements) {
    const Eigen::Vector2d q = pinning.Apply(m.t_s, Eigen::Vector2d(m.x_m, m.y_m));
    m.x_m = q.x();
    m.y_m = q.y();
    m.e_m = pinning.ErrorM(m.t_s, q);
  }
}

}  // namespace apmap::nav
