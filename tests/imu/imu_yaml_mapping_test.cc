#include "apmap/formats/imu/imu_yaml_mapping.h"

#include <gtest/gtest.h>

#include <cmath>

namespace apmap::formats {
namespace {

LabelledAllanCurve Curve(const char* axis, bool lines_usable) {
  LabelledAllanCurve c;
  c.axis = axis;
  c.readout.random_walk.usable = lines_usable;
  c.readout.random_walk.value = 1e-3;
  c.readout.wls_white = 2e-3;
  c.readout.rate_random_walk.usable = lines_usable;
  c.readout.rate_random_walk.value = 3e-5;
  c.readout.wls_rate_random_walk = 4e-5;
  c.readout.bias_instability = 5e-4;
  c.readout.min_deviation = 0.664 * 5e-4;
  c.readout.tau_at_min_s = 20.0;
  return c;
}

// The line fits when usable, else the weighted fit; the other axes and sensor stay empty.
TEST(ImuYamlFromAllan, UsesTheLinesOrTheWeightedFit) {
  const ImuYaml yaml = ImuYamlFromAllan({Curve("x", true), Curve("z", false)}, true, 0.01);
  EXPECT_DOUBLE_EQ(yaml.update_rate_hz, 100.0);
  EXPECT_TRUE(yaml.gyro.present);
  EXPECT_FALSE(yaml.accel.present);
  EXPECT_EQ(yaml.gyro.noise_density, Eigen::Vector3d(1e-3, 0.0, 2e-3));
  EXPECT_EQ(yaml.gyro.random_walk, Eigen::Vector3d(3e-5, 0.0, 4e-5));
  EXPECT_EQ(yaml.gyro.bias_instability, Eigen::Vector3d(5e-4, 0.0, 5e-4));
  EXPECT_EQ(yaml.gyro.tau_at_minimum_s, Eigen::Vector3d(20.0, 0.0, 20.0));
  const ImuYaml accel = ImuYamlFromAllan({Curve("y", true)}, false, 0.02);
  EXPECT_TRUE(accel.accel.present);
  EXPECT_DOUBLE_EQ(accel.accel.noise_density.y(), 1e-3);
  EXPECT_DOUBLE_EQ(accel.update_rate_hz, 50.0);
}

// At 100 Hz: white σ = N·√100 = 10·N, bias step σ = K·√0.01 = K/10.
TEST(ErrorModelFromImuYaml, DensitiesToPerSampleSigmas) {
  ImuYaml yaml;
  yaml.gyro.noise_density = Eigen::Vector3d(1e-3, 2e-3, 3e-3);
  yaml.gyro.random_walk = Eigen::Vector3d(1e-5, 2e-5, 3e-5);
  yaml.accel.noise_density = Eigen::Vector3d::Constant(2e-3);
  yaml.accel.random_walk = Eigen::Vector3d::Constant(4e-4);
  const imu::ImuErrorModel m = ErrorModelFromImuYaml(yaml, 100.0);
  EXPECT_NEAR(m.gyro.axis[1].white_sigma, 2e-2, 1e-15);
  EXPECT_NEAR(m.gyro.axis[2].bias_step_sigma, 3e-6, 1e-18);
  EXPECT_NEAR(m.accel.axis[0].white_sigma, 2e-2, 1e-15);
  EXPECT_NEAR(m.accel.axis[0].bias_step_sigma, 4e-5, 1e-18);
  EXPECT_EQ(m.gyro.axis[0].scale, 1.0);
  EXPECT_EQ(m.gyro.axis[0].bias, 0.0);
}

}  // namespace
}  // namespace apmap::formats
