#include "apmap/nav/replay.h"

#include <cmath>
#include <limits>

namespace apmap::nav {

ReplayResult ReplayNavigator(const NavigatorSettings& settings,
                             const std::vector<Vec3Sample>& accel,
                             const std::vector<Vec3Sample>& gyro,
                             const std::vector<Vec3Sample>& mag, const std::vector<WifiScan>& wifi,
                             const std::vector<Vec3Sample>& rotation_vector) {
  Navigator navigator(settings);
  ReplayResult result;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::size_t ia = 0, ig = 0, im = 0, iw = 0, ir = 0;
  bool first = true;
  while (ia < accel.size() || ig < gyro.size() || im < mag.size() || iw < wifi.size() ||
         ir < rotation_vector.size()) {
    // The rotation vector first at a tie, like the gyroscope: the heading of the instant.
    if (ir < rotation_vector.size()) {
      const double tr = rotation_vector[ir].t_s;
      if ((ia >= accel.size() || tr <= accel[ia].t_s) &&
          (ig >= gyro.size() || tr <= gyro[ig].t_s) && (im >= mag.size() || tr <= mag[im].t_s) &&
          (iw >= wifi.size() || tr <= wifi[iw].t_s)) {
        if (first) {
          first = false;
          result.trajectory.push_back(
              {tr, settings.tracker.start_position_m.x(), settings.tracker.start_position_m.y()});
        }
        navigator.PushRotationVector(tr, rotation_vector[ir].value);
        ++ir;
        continue;
      }
    }
    const double ta = ia < accel.size() ? accel[ia].t_s : kInf;
    const double tg = ig < gyro.size() ? gyro[ig].t_s : kInf;
    const double tm = im < mag.size() ? mag[im].t_s : kInf;
    const double tw = iw < wifi.size() ? wifi[iw].t_s : kInf;
    if (first) {
      first = false;
      const double t0 = std::min({ta, tg, tm, tw});
      result.trajectory.push_back(
          {t0, settings.tracker.start_position_m.x(), settings.tracker.start_position_m.y()});
    }
    if (tg <= ta && tg <= tm && tg <= tw) {
      navigator.PushGyroscope(gyro[ig].t_s, gyro[ig].value);
      ++ig;
    } else if (ta <= tm && ta <= tw) {
      const int new_steps = navigator.PushAccelerometer(accel[ia].t_s, accel[ia].value);
      for (int k = 0; k < new_steps; ++k) {
        const TrajectoryPoint& p = navigator.NewPoint(k);
        result.steps.push_back(p);
        result.step_accel_index.push_back(ia);
        result.trajectory.push_back({p.t_s, p.position_m.x(), p.position_m.y()});
      }
      ++ia;
    } else if (tm <= tw) {
      navigator.PushMagnetometer(mag[im].t_s, mag[im].value);
      ++im;
    } else {
      navigator.PushWifiScan(wifi[iw], &result.measurements);
      ++iw;
    }
  }
  result.status = navigator.status();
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
