// How imu.yaml (imu_yaml.h) maps to and from the imu layer: the Allan read-outs of
// `apmap allan` into the file, and the file's densities into the simulator's per-sample error
// model for `apmap simulate imu|ins`.
//
// Allan → imu.yaml, per axis of the curves given (the other axes stay 0):
//   noise_density    N = the −½ line at τ = 1 s when usable, else the weighted fit's N
//   random_walk      K = the +½ line when usable, else the weighted fit's K
//   bias_instability B = min σ / 0.664 (IEEE), plus the raw minimum and its τ (thesis)
//   update_rate = 1/τ0.
// imu.yaml → ImuErrorModel at rate f (dt = 1/f, noise_readout.h): per-sample white σ = N·√f,
// bias random-walk step σ = K·√dt, for each axis of both sensors; scale 1 and bias 0.
#pragma once

#include <vector>

#include "apmap/formats/imu/imu_outputs.h"
#include "apmap/formats/imu/imu_yaml.h"
#include "apmap/imu/imu_simulator.h"

namespace apmap::formats {

// curves: axes named "x", "y" or "z"; gyro: the gyroscope section (else the accelerometer);
// tau0_s > 0.
ImuYaml ImuYamlFromAllan(const std::vector<LabelledAllanCurve>& curves, bool gyro, double tau0_s);

// rate_hz > 0.
imu::ImuErrorModel ErrorModelFromImuYaml(const ImuYaml& yaml, double rate_hz);

}  // namespace apmap::formats
