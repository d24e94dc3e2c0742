#include "apmap/formats/imu/imu_yaml_mapping.h"

#include <cstddef>

#include "apmap/imu/noise_readout.h"

namespace apmap::formats {

ImuYaml ImuYamlFromAllan(const std::vector<LabelledAllanCurve>& curves, bool gyro, double tau0_s) {
  ImuYaml yaml;
  yaml.update_rate_hz = 1.0 / tau0_s;
  ImuSensorNoise& n = gyro ? yaml.gyro : yaml.accel;
  n.present = true;
  for (const LabelledAllanCurve& c : curves) {
    const int axis = c.axis[0] - 'x';
    const imu::NoiseReadout& r = c.readout;
    n.noise_density[axis] = r.random_walk.usable ? r.random_walk.value : r.wls_white;
    n.random_walk[axis] =
        r.rate_random_walk.usable ? r.rate_random_walk.value : r.wls_rate_random_walk;
    n.bias_instability[axis] = r.bias_instability;
    n.allan_minimum[axis] = r.min_deviation;
    n.tau_at_minimum_s[axis] = r.tau_at_min_s;
  }
  return yaml;
}

imu::ImuErrorModel ErrorModelFromImuYaml(const ImuYaml& yaml, double rate_hz) {
  imu::ImuErrorModel m;
  const double dt = 1.0 / rate_hz;
  for (std::size_t a = 0; a < 3; ++a) {
    const int i = static_cast<int>(a);
    m.gyro.axis[a].white_sigma = imu::WhiteSigmaFromRandomWalk(yaml.gyro.noise_density[i], dt);
    m.gyro.axis[a].bias_step_sigma =
        imu::BiasStepSigmaFromRateRandomWalk(yaml.gyro.random_walk[i], dt);
    m.accel.axis[a].white_sigma = imu::WhiteSigmaFromRandomWalk(yaml.accel.noise_density[i], dt);
    m.accel.axis[a].bias_step_sigma =
        imu::BiasStepSigmaFromRateRandomWalk(yaml.accel.random_walk[i], dt);
  }
  return m;
}

}  // namespace apmap::formats
