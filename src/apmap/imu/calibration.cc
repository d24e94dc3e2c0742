#include "apmap/imu/calibration.h"

#include <cmath>
#include <stdexcept>

namespace apmap::imu {

IdleStatistics ComputeIdleStatistics(std::span<const Vec3Sample> samples, double g_mps2) {
  if (samples.size() < 2) throw std::invalid_argument("idle statistics need at least 2 samples");
  if (!(g_mps2 > 0.0)) throw std::invalid_argument("gravity must be positive");
  IdleStatistics out;
  out.samples = samples.size();
  out.duration_s = samples.back().t_s - samples.front().t_s;
  long double sum[3] = {0, 0, 0};
  for (const Vec3Sample& s : samples) {
    for (int a = 0; a < 3; ++a) sum[a] += static_cast<long double>(s.value[a]);
  }
  const auto n = static_cast<long double>(samples.size());
  long double sum2[3] = {0, 0, 0};
  for (int a = 0; a < 3; ++a) out.mean[a] = static_cast<double>(sum[a] / n);
  for (const Vec3Sample& s : samples) {
    for (int a = 0; a < 3; ++a) {
      const long double d =
          static_cast<long double>(s.value[a]) - static_cast<long double>(out.mean[a]);
      sum2[a] += d * d;
    }
  }
  for (int a = 0; a < 3; ++a) out.std[a] = static_cast<double>(std::sqrt(sum2[a] / (n - 1)));
  out.mean.cwiseAbs().maxCoeff(&out.gravity_axis);
  out.gravity_scale = std::fabs(out.mean[out.gravity_axis]) / g_mps2;
  return out;
}

RotationCalibration CalibrateRotation(std::span<const Vec3Sample> gyro,
                                      const Eigen::Vector3d& bias_rad_s, double commanded_rad) {
  if (gyro.size() < 2) throw std::invalid_argument("rotation test needs at least 2 samples");
  if (!(commanded_rad > 0.0)) throw std::invalid_argument("commanded angle must be positive");
  RotationCalibration out;
  for (std::size_t k = 1; k < gyro.size(); ++k) {
    const double dt = gyro[k].t_s - gyro[k - 1].t_s;
    if (dt < 0.0) throw std::invalid_argument("time goes backwards in the rotation log");
    const Eigen::Vector3d w0 = gyro[k - 1].value - bias_rad_s;
    const Eigen::Vector3d w1 = gyro[k].value - bias_rad_s;
    out.net_angle_rad += 0.5 * dt * (w0 + w1);
    out.absolute_angle_rad += 0.5 * dt * (w0.cwiseAbs() + w1.cwiseAbs());
  }
  out.absolute_angle_rad.maxCoeff(&out.axis);
  out.scale_factor = out.absolute_angle_rad[out.axis] / commanded_rad;
  return out;
}

}  // namespace apmap::imu
