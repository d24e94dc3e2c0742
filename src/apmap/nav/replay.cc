#include "apmap/nav/replay.h"

#include <cmath>

namespace apmap::nav {

namespace {

// Pushes every sample into a navigator and records what ReplayResult holds.
class RecordingSink {
 public:
  RecordingSink(const NavigatorSettings& settings, ReplayResult& result)
      : navigator_(settings), result_(result) {}
  void OnRotationVector(const Vec3Sample& s) { navigator_.PushRotationVector(s.t_s, s.value); }
  void OnGyroscope(const Vec3Sample& s) { navigator_.PushGyroscope(s.t_s, s.value); }
  void OnMagnetometer(const Vec3Sample& s) { navigator_.PushMagnetometer(s.t_s, s.value); }
  void OnAccelerometer(std::size_t index, const Vec3Sample& s) {
    const int new_steps = navigator_.PushAccelerometer(s.t_s, s.value);
    for (int k = 0; k < new_steps; ++k) {
      const TrajectoryPoint& p = navigator_.NewPoint(k);
      result_.steps.push_back(p);
      result_.step_accel_index.push_back(index);
      result_.trajectory.push_back({p.t_s, p.position_m.x(), p.position_m.y()});
    }
  }
  void OnWifiScan(const WifiScan& scan) { navigator_.PushWifiScan(scan, &result_.measurements); }
  const Navigator& navigator() const { return navigator_; }

 private:
  Navigator navigator_;
  ReplayResult& result_;
};

}  // namespace

ReplayResult ReplayNavigator(const NavigatorSettings& settings,
                             const std::vector<Vec3Sample>& accel,
                             const std::vector<Vec3Sample>& gyro,
                             const std::vector<Vec3Sample>& mag, const std::vector<WifiScan>& wifi,
                             const std::vector<Vec3Sample>& rotation_vector) {
  ReplayResult result;
  const RecordedStreams streams{accel, gyro, mag, rotation_vector, wifi};
  const double t0_s = streams.FirstTimeS();
  if (std::isfinite(t0_s)) {
    result.trajectory.push_back(
        {t0_s, settings.tracker.start_position_m.x(), settings.tracker.start_position_m.y()});
  }
  RecordingSink sink(settings, result);
  ReplayInTimeOrder(streams, sink);
  result.status = sink.navigator().status();
  return result;
}

StartPose StartPoseFromTruth(const std::vector<TruthPoint>& truth) {
  StartPose pose;
  if (truth.empty()) return pose;
  pose.position_m = Eigen::Vector2d(truth.front().x_m, truth.front().y_m);
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const Eigen::Vector2d d = Eigen::Vector2d(truth[i].x_m, truth[i].y_m) - pose.position_m;
    if (d.norm() > 0.01) {
      pose.heading_rad = std::atan2(-d.x(), d.y());
      pose.usable = true;
      break;
    }
  }
  return pose;
}

}  // namespace apmap::nav
