// IMU noise parameters as a Kalibr-style `imu.yaml` (Furgale et al.; also written by
// allan_variance_ros), plus apmap keys with per-axis values and the thesis' read-outs.
//
//   accelerometer_noise_density: 2.0e-03   # [ m / s^2 / sqrt(Hz) ]  white noise N (= VRW)
//   accelerometer_random_walk:   3.0e-05   # [ m / s^3 / sqrt(Hz) ]  bias random walk K
//   gyroscope_noise_density:     1.0e-03   # [ rad / s / sqrt(Hz) ]  white noise N (= ARW)
//   gyroscope_random_walk:       2.0e-05   # [ rad / s^2 / sqrt(Hz) ] bias random walk K
//   update_rate:                 100.0     # [ Hz ]
//
// Kalibr's keys are continuous-time densities (per-sample σ = N·√rate, random-walk step
// K/√rate); apmap writes the largest axis value there (conservative), and the per-axis values
// as `apmap_<key>_xyz: [x, y, z]`, plus `apmap_<sensor>_bias_instability_xyz` (IEEE, min/0.664)
// and `apmap_<sensor>_allan_minimum_xyz` / `_tau_at_minimum_s_xyz` (the thesis' raw read-out).
// Note imu_utils' "gyr_w" is the raw minimum and its "gyr_n" changed meaning in 2018
// (docs/imu.md). The reader accepts `key: value` and `key: [a, b, c]` lines and '#' comments;
// anything else is a ParseError (file:line).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <istream>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace apmap::formats {

struct ImuSensorNoise {
  Eigen::Vector3d noise_density = Eigen::Vector3d::Zero();     // N per axis
  Eigen::Vector3d random_walk = Eigen::Vector3d::Zero();       // K per axis
  Eigen::Vector3d bias_instability = Eigen::Vector3d::Zero();  // B = min/0.664 per axis
  Eigen::Vector3d allan_minimum = Eigen::Vector3d::Zero();
  Eigen::Vector3d tau_at_minimum_s = Eigen::Vector3d::Zero();
  bool present = false;
};

struct ImuYaml {
  ImuSensorNoise accel;  // SI: m/s² based
  ImuSensorNoise gyro;   // SI: rad/s based
  double update_rate_hz = 0.0;
  std::string rostopic = "/imu0";
};

void WriteImuYaml(std::ostream& out, const ImuYaml& yaml);
void WriteImuYaml(const std::filesystem::path& path, const ImuYaml& yaml);

// Reads the Kalibr keys (scalar → all axes) and, when present, apmap's per-axis keys (which
// win). Unknown keys are ignored. A number that does not parse is a ParseError.
ImuYaml ParseImuYaml(std::istream& in, const std::string& name);
ImuYaml ReadImuYaml(const std::filesystem::path& path);

}  // namespace apmap::formats
