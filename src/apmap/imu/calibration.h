// Static sensor calibration (thesis §3.1.1, §3.1.4, §3.2.2, §3.2.3, Tables 3.1–3.5).
//
// - Idle statistics: per-axis mean and standard deviation of a still log. For a gyroscope the
//   mean is the constant bias b_ω (Table 3.5). For an accelerometer lying with one axis along
//   gravity, that axis' scale factor is K = mean/g (§3.2.2: 10.1236/9.81 ≈ 1.0320).
// - Rotation test (§3.2.3): the bias-free rate of the rotated axis is integrated (trapezoid)
//   to the accumulated angle; K = accumulated/commanded (3778°/3600° ≈ 1.049). The thesis
//   turned the phone 10 turns one way then 10 back, so both the net angle and the absolute
//   angle ∫|ω|dt are reported; K uses the absolute angle, so the --angle to give is the total
//   turned (7200° for 10 + 10 turns) — or the net angle of a one-way test.
#pragma once

#include <Eigen/Core>
#include <span>

#include "apmap/core/samples.h"

namespace apmap::imu {

struct IdleStatistics {
  std::size_t samples = 0;
  double duration_s = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // sensor unit (SI)
  Eigen::Vector3d std = Eigen::Vector3d::Zero();   // sample standard deviation (n − 1)
  int gravity_axis = -1;       // axis with the largest |mean| (accelerometer), 0 = x
  double gravity_scale = 0.0;  // K = |mean[gravity_axis]|/g, accelerometer only
};

// Per-axis mean/std in long double (a 10-hour log has ~10⁷ samples). g_mps2 > 0 is the gravity
// magnitude for the scale factor (the thesis uses 9.81). Throws std::invalid_argument for < 2
// samples or g ≤ 0.
IdleStatistics ComputeIdleStatistics(std::span<const Vec3Sample> samples, double g_mps2);

struct RotationCalibration {
  int axis = -1;                                            // axis with the largest absolute angle
  Eigen::Vector3d net_angle_rad = Eigen::Vector3d::Zero();  // ∫(ω − b) dt
  Eigen::Vector3d absolute_angle_rad = Eigen::Vector3d::Zero();  // ∫|ω − b| dt
  double scale_factor = 0.0;                                     // absolute_angle[axis]/commanded
};

// bias_rad_s: the gyroscope's constant bias (e.g. an idle mean), subtracted first;
// commanded_rad > 0. Throws std::invalid_argument for < 2 samples, time going backwards or a
// commanded angle ≤ 0.
RotationCalibration CalibrateRotation(std::span<const Vec3Sample> gyro,
                                      const Eigen::Vector3d& bias_rad_s, double commanded_rad);

}  // namespace apmap::imu
